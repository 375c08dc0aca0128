// Scene files: defaults, every key optional, errors that name the key path.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "clouds/error.h"
#include "clouds/scene.h"

using namespace clouds;

namespace {
std::string errorOf(const std::string& json) {
  try {
    parseScene(json, "test.json");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Scene, EmptyObjectIsTheDemo) {
  Scene s = parseScene("{}");
  Scene d = demoScene();
  EXPECT_EQ(s.clouds.steps, 128);
  EXPECT_EQ(s.clouds.downsample, 2);
  EXPECT_EQ(s.clouds.jitter, Jitter::Blue);
  EXPECT_FLOAT_EQ(s.clouds.coverage, 1.05f);
  EXPECT_FLOAT_EQ(s.camera.position[1], 3.69f);
  EXPECT_FLOAT_EQ(s.camera.rotation_deg[1], 77.9f);
  EXPECT_FLOAT_EQ(s.sun.elevation_deg, 50.f);
  EXPECT_EQ(s.width, d.width);
  EXPECT_TRUE(s.textures.shape.empty());
  EXPECT_EQ(s.background.kind, BackgroundKind::Sky);
}

TEST(Scene, KeysOverrideDefaults) {
  Scene s = parseScene(R"({"format":"libclouds-scene/1","image":{"width":64,"height":32},
    "clouds":{"steps":64,"jitter":"white","coverage":0.5,"cloud_base_color":[0.1,0.2,0.3],
              "gradient_low":[0,0.1,0.2,0.3],"slow_lighting":true,"frames":4,"seed":9},
    "camera":{"rotation_deg":[-10,0,0]},"sun":{"elevation_deg":-10},
    "textures":{"shape":"shape.tga","detail":null},"weather":{"seed":3,"next_seed":4,"blend":0.5},
    "background":[0.1,0.2,0.3]})",
                       "t", "/tmp/base");
  EXPECT_EQ(s.width, 64);
  EXPECT_EQ(s.clouds.steps, 64);
  EXPECT_EQ(s.clouds.jitter, Jitter::White);
  EXPECT_FLOAT_EQ(s.clouds.coverage, 0.5f);
  EXPECT_FLOAT_EQ(s.clouds.cloud_base_color[2], 0.3f);
  EXPECT_FLOAT_EQ(s.clouds.gradient_low[3], 0.3f);
  EXPECT_TRUE(s.clouds.slow_lighting);
  EXPECT_EQ(s.clouds.frames, 4);
  EXPECT_EQ(s.clouds.seed, 9u);
  EXPECT_EQ(s.textures.shape, "shape.tga");
  EXPECT_EQ(*s.weather.next_seed, 4u);
  EXPECT_EQ(s.background.kind, BackgroundKind::Color);
  EXPECT_EQ(s.baseDir, "/tmp/base");
}

TEST(Scene, ErrorsNameTheKeyPath) {
  EXPECT_EQ(errorOf(R"({"clouds":{"coverage":"lots"}})"),
            "test.json: clouds.coverage: expected a number in [0, 2], got \"lots\"");
  EXPECT_NE(errorOf(R"({"clouds":{"coverage":2.5}})").find("clouds.coverage"), std::string::npos);
  EXPECT_NE(errorOf(R"({"clouds":{"covrage":1}})").find("clouds.covrage: unknown key"), std::string::npos);
  EXPECT_NE(errorOf(R"({"camra":{}})").find("camra: unknown key"), std::string::npos);
  EXPECT_NE(errorOf(R"({"clouds":{"steps":0}})").find("clouds.steps"), std::string::npos);
  EXPECT_NE(errorOf(R"({"clouds":{"steps":12.5}})").find("clouds.steps"), std::string::npos);
  EXPECT_NE(errorOf(R"({"clouds":{"jitter":"pink"}})").find("clouds.jitter"), std::string::npos);
  EXPECT_NE(errorOf(R"({"clouds":{"temporal":1}})").find("clouds.temporal"), std::string::npos);
  EXPECT_NE(errorOf(R"({"camera":{"position":[1,2]}})").find("camera.position"), std::string::npos);
  EXPECT_NE(errorOf(R"({"sun":{"elevation_deg":91}})").find("sun.elevation_deg"), std::string::npos);
  EXPECT_NE(errorOf(R"({"image":{"width":-4}})").find("image.width"), std::string::npos);
  EXPECT_NE(errorOf(R"({"textures":{"shape":3}})").find("textures.shape"), std::string::npos);
  EXPECT_NE(errorOf(R"({"format":"v2"})").find("format"), std::string::npos);
  EXPECT_NE(errorOf(R"({"clouds":{"low_freq_min":0.9,"low_freq_max":0.5}})").find("clouds.low_freq_min"),
            std::string::npos);
  EXPECT_NE(errorOf(R"([1,2])").find("expected an object"), std::string::npos);
  EXPECT_NE(errorOf(R"({"clouds":{)").find("test.json: malformed JSON"), std::string::npos);
}

TEST(Scene, RoundTripsThroughJson) {
  Scene s = defaultScene();
  s.clouds.steps = 77;
  s.clouds.jitter = Jitter::Off;
  s.weather.next_seed = 5;
  Scene r = parseScene(sceneToJson(s));
  EXPECT_EQ(r.clouds.steps, 77);
  EXPECT_EQ(r.clouds.jitter, Jitter::Off);
  EXPECT_FLOAT_EQ(r.camera.rotation_deg[0], s.camera.rotation_deg[0]);
  EXPECT_EQ(*r.weather.next_seed, 5u);
  EXPECT_EQ(sceneToJson(r), sceneToJson(s));
}

// The preset is the built-in default's view as the shader renders it, one frame: what a GPU
// port's frame of that view is compared with. It must follow any change of defaultScene().
TEST(Scene, SingleFramePresetIsTheDefaultViewInOneFrame) {
  Scene want = defaultScene();
  ASSERT_GT(want.clouds.frames, 1);
  want.clouds.frames = 1;
  Scene preset = loadScene(std::string(CLOUDS_SOURCE_DIR) + "/scenes/presets/single-frame.json");
  preset.baseDir.clear();
  EXPECT_EQ(sceneToJson(preset), sceneToJson(want));
}

TEST(Scene, MissingFileIsAClearError) {
  try {
    loadScene("/nonexistent/scene.json");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scene.json"), std::string::npos);
  }
}

TEST(Scene, ValidateCatchesOutOfRangeValuesSetInCode) {
  Scene s = demoScene();
  validateScene(s);
  s.clouds.coverage = 3.f;
  EXPECT_THROW(validateScene(s), Error);
  s = demoScene();
  s.clouds.density = NAN;
  EXPECT_THROW(validateScene(s), Error);
}

TEST(Scene, ShortcutSwitchesDefaultToTheOriginalAndRoundTrip) {
  Scene d = parseScene("{}");
  EXPECT_TRUE(d.clouds.big_steps);
  EXPECT_EQ(d.clouds.early_termination, 0.99f);
  Scene s = parseScene(R"({"clouds":{"big_steps":false,"early_termination":1}})");
  EXPECT_FALSE(s.clouds.big_steps);
  EXPECT_EQ(s.clouds.early_termination, 1.f);
  EXPECT_EQ(parseScene(R"({"clouds":{"early_termination":0}})").clouds.early_termination, 0.f);
  Scene r = parseScene(sceneToJson(s));
  EXPECT_FALSE(r.clouds.big_steps);
  EXPECT_EQ(r.clouds.early_termination, 1.f);
  r = parseScene(sceneToJson(d));
  EXPECT_TRUE(r.clouds.big_steps);
  EXPECT_EQ(r.clouds.early_termination, 0.99f);
}

TEST(Scene, LightCutoffReadsWritesAndNamesItsKey) {
  EXPECT_EQ(parseScene("{}").clouds.light_cutoff, 0.f);
  const Scene s = parseScene(R"({"clouds":{"light_cutoff":0.05}})");
  EXPECT_EQ(s.clouds.light_cutoff, 0.05f);
  EXPECT_EQ(parseScene(sceneToJson(s)).clouds.light_cutoff, 0.05f);
  EXPECT_EQ(errorOf(R"({"clouds":{"light_cutoff":1.5}})"),
            "test.json: clouds.light_cutoff: expected a number in [0, 1], got 1.5");
  EXPECT_EQ(errorOf(R"({"clouds":{"light_cutoff":"on"}})"),
            "test.json: clouds.light_cutoff: expected a number in [0, 1], got \"on\"");
}

TEST(Scene, BadShortcutSwitchesNameTheKey) {
  EXPECT_EQ(errorOf(R"({"clouds":{"early_termination":1.5}})"),
            "test.json: clouds.early_termination: expected a number in [0, 1], got 1.5");
  EXPECT_EQ(errorOf(R"({"clouds":{"early_termination":-0.1}})"),
            "test.json: clouds.early_termination: expected a number in [0, 1], got -0.1");
  EXPECT_EQ(errorOf(R"({"clouds":{"early_termination":"off"}})"),
            "test.json: clouds.early_termination: expected a number in [0, 1], got \"off\"");
  EXPECT_NE(errorOf(R"({"clouds":{"early_termination":null}})").find("clouds.early_termination: expected a number"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"clouds":{"early_termination":true}})").find("clouds.early_termination: expected a number"),
            std::string::npos);
  EXPECT_EQ(errorOf(R"({"clouds":{"big_steps":0}})"), "test.json: clouds.big_steps: expected true or false, got 0");
  EXPECT_EQ(errorOf(R"({"clouds":{"big_steps":"no"}})"),
            "test.json: clouds.big_steps: expected true or false, got \"no\"");
  Scene s = demoScene();
  s.clouds.early_termination = 1.01f;
  try {
    validateScene(s);
    ADD_FAILURE() << "1.01 accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("clouds.early_termination"), std::string::npos) << e.what();
  }
  s.clouds.early_termination = NAN;
  EXPECT_THROW(validateScene(s), Error);
}

TEST(Scene, BackgroundKeywordsAndTheirErrors) {
  EXPECT_EQ(parseScene(R"({"background":"sky"})").background.kind, BackgroundKind::Sky);
  EXPECT_EQ(parseScene(R"({"background":"gradient"})").background.kind, BackgroundKind::Gradient);
  EXPECT_EQ(parseScene(R"({"background":"none"})").background.kind, BackgroundKind::None);
  const Scene img = parseScene(R"({"background":"plates/bg.png"})");
  EXPECT_EQ(img.background.kind, BackgroundKind::Image);
  EXPECT_EQ(img.background.image, "plates/bg.png");
  EXPECT_EQ(parseScene(R"({"background":"bg.exr"})").background.kind, BackgroundKind::Image);
  // a bare word is a misspelt keyword, not a file
  const std::string typo = errorOf(R"({"background":"gradiant"})");
  EXPECT_EQ(typo.rfind("test.json: background: expected \"sky\", \"gradient\", \"none\"", 0), 0u) << typo;
  EXPECT_NE(typo.find("got \"gradiant\""), std::string::npos) << typo;
  EXPECT_NE(errorOf(R"({"background":""})").find("background: expected"), std::string::npos);
  EXPECT_NE(errorOf(R"({"background":3})").find("background: expected"), std::string::npos);
  EXPECT_NE(errorOf(R"({"background":[1,2]})").find("background: expected"), std::string::npos);
  EXPECT_NE(errorOf(R"({"background":{"sky":1}})").find("background: expected"), std::string::npos);
  // every kind round-trips through the file a plate's header carries
  for (const char* b : {R"("sky")", R"("gradient")", R"("none")", R"([0.5, 0.25, 1])", R"("x/bg.png")"}) {
    const Scene s = parseScene(std::string(R"({"background":)") + b + "}");
    const Scene r = parseScene(sceneToJson(s));
    EXPECT_EQ(r.background.kind, s.background.kind) << b;
    EXPECT_EQ(r.background.image, s.background.image) << b;
    EXPECT_EQ(r.background.color, s.background.color) << b;
  }
}

TEST(Scene, SkyTurbidityReadsWritesAndNamesItsKey) {
  EXPECT_EQ(parseScene("{}").sky.turbidity, 2.f);
  EXPECT_EQ(defaultScene().sky.turbidity, 2.f);
  const Scene s = parseScene(R"({"sky":{"turbidity":6.5}})");
  EXPECT_EQ(s.sky.turbidity, 6.5f);
  EXPECT_EQ(parseScene(sceneToJson(s)).sky.turbidity, 6.5f);
  EXPECT_EQ(errorOf(R"({"sky":{"turbidity":1.5}})"), "test.json: sky.turbidity: expected a number in [2, 10], got 1.5");
  EXPECT_EQ(errorOf(R"({"sky":{"turbidity":12}})"), "test.json: sky.turbidity: expected a number in [2, 10], got 12");
  EXPECT_EQ(errorOf(R"({"sky":{"turbidity":"clear"}})"),
            "test.json: sky.turbidity: expected a number in [2, 10], got \"clear\"");
  EXPECT_EQ(errorOf(R"({"sky":{"turbidty":3}})"), "test.json: sky.turbidty: unknown key");
  EXPECT_EQ(errorOf(R"({"sky":3})"), "test.json: sky: expected an object, got 3");
  Scene bad = demoScene();
  bad.sky.turbidity = NAN;
  try {
    validateScene(bad);
    ADD_FAILURE() << "NaN accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("sky.turbidity"), std::string::npos) << e.what();
  }
  bad.sky.turbidity = 10.5f;
  EXPECT_THROW(validateScene(bad), Error);
}
