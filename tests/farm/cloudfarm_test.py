#!/usr/bin/env python3
"""tools/cloudfarm without a cluster: its frame ranges against cloudrender's, the array plan,
the scripts, the file checks behind --resubmit and the sbatch commands it runs, the latter
through stand-in sbatch/squeue/scontrol programs that record their arguments.

    cloudfarm_test.py CLOUDRENDER
"""

import importlib.machinery
import importlib.util
import json
import os
import shlex
import shutil
import stat
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
FARM = os.path.join(HERE, "..", "..", "tools", "cloudfarm")
CLOUDRENDER = None  # set from argv
SMALL = ["--width", "64", "--height", "36", "--steps", "32"]


def load_farm():
    loader = importlib.machinery.SourceFileLoader("cloudfarm", FARM)
    spec = importlib.util.spec_from_loader("cloudfarm", loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module


cf = load_farm()


def read(path, mode="r"):
    with open(path, mode) as f:
        return f.read()


def write(path, text):
    with open(path, "w") as f:
        f.write(text)


def executable(path, text):
    with open(path, "w") as f:
        f.write(text)
    os.chmod(path, os.stat(path).st_mode | stat.S_IXUSR | stat.S_IXGRP | stat.S_IXOTH)
    return path


class Scratch(unittest.TestCase):
    """A scratch folder with stand-ins for Slurm's commands on the PATH: sbatch appends its
    arguments to sbatch.log and answers with job ids 100, 101, ...; squeue prints $FAKE_QUEUE;
    scontrol reports $FAKE_MAX_ARRAY as MaxArraySize."""

    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="cloudfarm-test-")
        bin_dir = os.path.join(self.dir, "bin")
        os.mkdir(bin_dir)
        executable(os.path.join(bin_dir, "sbatch"), f"""#!/bin/sh
echo "$*" >> {self.dir}/sbatch.log
n=$(cat {self.dir}/next 2>/dev/null || echo 100)
echo $((n + 1)) > {self.dir}/next
echo "$n;cluster"
""")
        executable(os.path.join(bin_dir, "squeue"), '#!/bin/sh\n[ -n "$FAKE_QUEUE" ] && echo "$FAKE_QUEUE"\nexit 0\n')
        executable(os.path.join(bin_dir, "scontrol"), '#!/bin/sh\necho "MaxArraySize            = ${FAKE_MAX_ARRAY:-1001}"\n')
        # a cloudrender that says it has --crop, whether or not this build's has it yet: the
        # plan and scripts of tiles do not depend on it
        self.crop_render = executable(os.path.join(bin_dir, "cloudrender-crop"), f"""#!/bin/sh
if [ "$1" = --help ]; then "{CLOUDRENDER}" --help; echo "  --crop X0,Y0,X1,Y1"; exit 0; fi
exec "{CLOUDRENDER}" "$@"
""")
        self.env = dict(os.environ, PATH=bin_dir + os.pathsep + os.environ["PATH"])
        self.env.pop("FAKE_QUEUE", None)

    def tearDown(self):
        shutil.rmtree(self.dir, ignore_errors=True)

    def path(self, *names):
        return os.path.join(self.dir, *names)

    def farm(self, *args, extra=SMALL, env=None, render=None):
        cmd = [sys.executable, FARM, "--cloudrender", render or CLOUDRENDER] + list(args) + ["--"] + extra
        return subprocess.run(cmd, cwd=self.dir, env=dict(self.env, **(env or {})), stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, text=True)

    def sbatch_calls(self):
        try:
            with open(self.path("sbatch.log")) as f:
                return [line.split() for line in f.read().splitlines()]
        except FileNotFoundError:
            return []

    def render(self, frames, pattern, *more):
        run = subprocess.run([CLOUDRENDER] + SMALL + ["-q", "--range", frames, "-o", self.path(pattern)] + list(more),
                             stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        self.assertEqual(run.returncode, 0, run.stdout)


class Ranges(unittest.TestCase):
    def test_ranges(self):
        self.assertEqual(cf.parse_range("7"), [7])
        self.assertEqual(cf.parse_range("1-240x2")[:3], [1, 3, 5])
        self.assertEqual(cf.parse_range("1-240x2")[-1], 239)
        self.assertEqual(cf.parse_range("-5-5x5"), [-5, 0, 5])
        for bad in ("5-1", "1-4x0", "one", "1-", "1-4y2", ""):
            with self.assertRaises(cf.FarmError, msg=bad):
                cf.parse_range(bad)

    def test_chunks_keep_the_step(self):
        self.assertEqual(cf.range_text([1, 3, 5]), "1-5x2")
        self.assertEqual(cf.range_text([4, 5]), "4-5")
        self.assertEqual(cf.range_text([9]), "9")

    def test_names_pad_as_cloudrender(self):
        self.assertEqual(cf.expand("p.####.exr", 7), "p.0007.exr")
        self.assertEqual(cf.expand("p.####.exr", -7), "p.-0007.exr")
        self.assertEqual(cf.expand("p.#.exr", 123), "p.123.exr")
        self.assertEqual(cf.tile_pattern("/o/plate.####.exr", "t03"), "/o/tiles/plate.####.t03.exr")

    def test_index_lists(self):
        self.assertEqual(cf.compress_indices([3, 7, 9, 10, 11, 12]), "3,7,9-12")
        self.assertEqual(cf.compress_indices([0]), "0")
        self.assertEqual(cf.compress_indices([5, 4, 0, 1]), "0-1,4-5")


class RangesAsCloudrenderRendersThem(Scratch):
    def test_the_same_frames_and_names(self):
        for text in ("3", "-2-2x2", "5-9x3"):
            self.render(text, f"r{text}/p.#.exr")
            want = sorted(os.path.basename(cf.expand("p.#.exr", f)) for f in cf.parse_range(text))
            self.assertEqual(sorted(os.listdir(self.path(f"r{text}"))), want, text)


class Tiles(unittest.TestCase):
    def test_tiles_cover_the_frame_once(self):
        for w, h, c, r, align in ((64, 36, 2, 2, 2), (1920, 1080, 4, 3, 2), (101, 7, 3, 7, 4), (5, 5, 5, 1, 1)):
            boxes = cf.tile_boxes(w, h, c, r, align)
            self.assertEqual(len(boxes), c * r)
            covered = [[0] * w for _ in range(h)]
            for x0, y0, x1, y1 in boxes:
                self.assertTrue(0 <= x0 < x1 <= w and 0 <= y0 < y1 <= h, (w, h, c, r, boxes))
                for y in range(y0, y1):
                    for x in range(x0, x1):
                        covered[y][x] += 1
            self.assertTrue(all(v == 1 for row in covered for v in row), (w, h, c, r))
        # edges on whole cloud-image pixels where the frame allows
        self.assertTrue(all(x % 2 == 0 and y % 2 == 0 for b in cf.tile_boxes(1920, 1080, 4, 3, 2) for x, y in
                            ((b[0], b[1]), (b[2], b[3]))))


class FileChecks(Scratch):
    def test_a_whole_exr_reads_and_any_cut_does_not(self):
        self.render("1", "p.#.exr")
        good = self.path("p.1.exr")
        full = ((0, 0, 63, 35), (0, 0, 63, 35))
        self.assertEqual(cf.exr_windows(good), full)
        data = read(good, "rb")
        cut = self.path("cut.exr")
        for n in list(range(0, len(data), max(1, len(data) // 97))) + [len(data) - 1]:
            with open(cut, "wb") as f:
                f.write(data[:n])
            self.assertIsNone(cf.exr_windows(cut), f"cut at {n} of {len(data)} bytes")
        self.assertIsNone(cf.exr_windows(self.path("missing.exr")))
        with open(cut, "wb") as f:
            f.write(b"not an EXR at all")
        self.assertIsNone(cf.exr_windows(cut))

    def test_a_file_never_closed(self):
        # OpenEXR writes the offset table as zeros and fills it in when the file is closed

        self.render("1", "p.#.exr")
        data = bytearray(read(self.path("p.1.exr"), "rb"))
        # the header's end: the first empty attribute name after the magic and version
        pos = 8
        while data[pos] != 0:
            pos = data.index(0, pos) + 1          # name
            pos = data.index(0, pos) + 1          # type
            size = int.from_bytes(data[pos:pos + 4], "little")
            pos += 4 + size
        data[pos + 1:pos + 9] = bytes(8)         # the first chunk's offset, as before close()
        with open(self.path("open.exr"), "wb") as f:
            f.write(data)
        self.assertIsNone(cf.exr_windows(self.path("open.exr")))

    def test_png(self):
        self.render("1", "p.#.exr", "--preview", self.path("p.#.png"))
        good = self.path("p.1.png")
        self.assertTrue(cf.png_complete(good))
        data = read(good, "rb")
        for n in (0, 8, 40, len(data) // 2, len(data) - 1):
            with open(self.path("cut.png"), "wb") as f:
                f.write(data[:n])
            self.assertFalse(cf.png_complete(self.path("cut.png")), n)
        flipped = bytearray(data)
        flipped[len(data) // 2] ^= 0x40
        with open(self.path("flip.png"), "wb") as f:
            f.write(flipped)
        self.assertFalse(cf.png_complete(self.path("flip.png")))


class Submission(Scratch):
    def test_sequence_array_and_scripts(self):
        run = self.farm("--range", "1-10x2", "--chunk", "2", "--throttle", "3", "--partition", "render",
                        "--time", "00:10:00", "--cpus-per-task", "2", "-o", "out/plate.####.exr",
                        "--preview", "out/plate.####.png")
        self.assertEqual(run.returncode, 0, run.stdout)
        self.assertIn("submitted job 100, array 0-2%3: 3 tasks (5 frames, 2 per task, 64x36)", run.stdout)
        calls = self.sbatch_calls()
        self.assertEqual(len(calls), 1, calls)  # no stitch job without tiles
        self.assertEqual(calls[0][:2], ["--parsable", "--array=0-2%3"])
        script = read(self.path("out", "farm", "plate", "render.sbatch"))
        for line in ("#SBATCH --partition=render", "#SBATCH --time=00:10:00", "#SBATCH --cpus-per-task=2",
                     f"#SBATCH --output={self.path('out', 'farm', 'plate', 'logs')}/%A_%a.out",
                     f"  0) set -- --range 1-3x2 -o {shlex.quote(self.path('out', 'plate.####.exr'))} --preview "
                     f"{shlex.quote(self.path('out', 'plate.####.png'))} ;;",
                     "  1) set -- --range 5-7x2", "  2) set -- --range 9 -o"):
            self.assertIn(line, script)
        self.assertIn("--skip-existing", script)
        self.assertIn('--threads "${SLURM_CPUS_PER_TASK:-0}"', script)
        plan = json.loads(read(self.path("out", "farm", "plate", "plan.json")))
        self.assertEqual([t["range"] for t in plan["tasks"]], ["1-3x2", "5-7x2", "9"])

    def test_the_script_runs_its_index(self):
        # the generated script itself, outside Slurm: index 1 renders frames 3 and 4 only
        self.assertEqual(self.farm("--range", "1-4", "--chunk", "2", "-o", "out/p.####.exr").returncode, 0)
        run = subprocess.run(["bash", self.path("out", "farm", "p", "render.sbatch")], cwd=self.dir,
                             env=dict(self.env, SLURM_ARRAY_TASK_ID="1"), stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True)
        self.assertEqual(run.returncode, 0, run.stdout)
        self.assertEqual(sorted(f for f in os.listdir(self.path("out")) if f.endswith(".exr")),
                         ["p.0003.exr", "p.0004.exr"])
        run = subprocess.run(["bash", self.path("out", "farm", "p", "render.sbatch")], cwd=self.dir,
                             env=dict(self.env, SLURM_ARRAY_TASK_ID="9"), stdout=subprocess.PIPE,
                             stderr=subprocess.STDOUT, text=True)
        self.assertEqual(run.returncode, 2, run.stdout)
        self.assertIn("no task 9", run.stdout)

    def test_tiles_and_the_stitch_job(self):
        run = self.farm("--range", "1-3", "--tiles", "2x2", "-o", "out/plate.####.exr", "--cloudstitch", "/bin/true",
                        render=self.crop_render)
        self.assertEqual(run.returncode, 0, run.stdout)
        self.assertIn("array 0-11: 12 tasks (3 frames x 4 tiles, 64x36); stitch job 101 after 100", run.stdout)
        calls = self.sbatch_calls()
        self.assertEqual(calls[1][:3], ["--parsable", "--dependency=afterok:100", "--kill-on-invalid-dep=yes"])
        script = read(self.path("out", "farm", "plate", "render.sbatch"))
        tile = lambda name: shlex.quote(self.path("out", "tiles", name))
        # index = frame chunk * 4 + tile, tiles row by row from the top
        self.assertIn(f"  0) set -- --range 1 -o {tile('plate.####.t00.exr')} --crop 0,0,32,18 ;;", script)
        self.assertIn(f"  3) set -- --range 1 -o {tile('plate.####.t03.exr')} --crop 32,18,64,36 ;;", script)
        self.assertIn(f"  6) set -- --range 2 -o {tile('plate.####.t02.exr')} --crop 0,18,32,36 ;;", script)
        stitch = read(self.path("out", "farm", "plate", "stitch.sbatch"))
        parts = " ".join(tile(f"plate.0002.t0{t}.exr") for t in range(4))
        self.assertIn(f"    2) /bin/true -o {self.path('out', 'plate.0002.exr')} {parts} ;;", stitch)

    def test_resubmit_submits_what_is_missing(self):
        self.render("1-8", "out/plate.####.exr")
        os.remove(self.path("out", "plate.0003.exr"))                       # index 2
        with open(self.path("out", "plate.0007.exr"), "r+b") as f:          # index 6, cut short
            f.truncate(5000)
        with open(self.path("out", "plate.0008.exr"), "wb") as f:           # index 7, not an EXR
            f.write(b"damaged")
        run = subprocess.run([CLOUDRENDER, "--width", "32", "--height", "18", "--steps", "32", "-q",  # index 3:
                              "-o", self.path("out", "plate.0004.exr")], stdout=subprocess.PIPE)   # another size
        self.assertEqual(run.returncode, 0)
        write(self.path("out", "plate.0005.exr.tmp-4242-00c0ffee00c0ffee"), "half")  # a killed writer's
        run = self.farm("--range", "1-8", "-o", "out/plate.####.exr", "--resubmit", "--throttle", "2")
        self.assertEqual(run.returncode, 0, run.stdout)
        self.assertIn("array 2-3,6-7%2: 4 of 8 tasks", run.stdout)
        self.assertIn("plate.0005.exr.tmp-4242-00c0ffee00c0ffee", run.stdout)
        self.assertFalse(os.path.exists(self.path("out", "plate.0005.exr.tmp-4242-00c0ffee00c0ffee")))
        # the size is the job's: at 32x18 frame 4 is the one already there
        run = self.farm("--range", "1-8", "-o", "out/plate.####.exr", "--resubmit", "--dry-run",
                        extra=["--width", "32", "--height", "18", "--steps", "32"])
        self.assertIn("--array=0-2,4-7 ", run.stdout)

    def test_resubmit_of_tiles(self):
        tiles = self.path("out", "tiles")
        os.makedirs(tiles)
        # frame 1 whole (its tiles may be gone), frame 2 with tile 1 missing, frame 3 with no tiles
        self.render("1", "out/plate.####.exr")
        args = ["--range", "1-3", "--tiles", "2x1", "-o", "out/plate.####.exr", "--cloudstitch", "/bin/true"]
        self.assertEqual(self.farm(*args, "--dry-run", render=self.crop_render).returncode, 0)
        boxes = json.loads(read(self.path("out", "farm", "plate", "plan.json")))["tiles"]
        self.assertEqual([b["crop"] for b in boxes], [[0, 0, 32, 36], [32, 0, 64, 36]])
        # a tile as the crop writes it: the whole display window, the box as data window
        self.write_tile(os.path.join(tiles, "plate.0002.t00.exr"), (0, 0, 31, 35))
        self.write_tile(os.path.join(tiles, "plate.0002.t01.exr"), (0, 0, 63, 35))  # not a tile: the whole frame
        run = self.farm(*args, "--resubmit", render=self.crop_render)
        self.assertEqual(run.returncode, 0, run.stdout)
        # index = chunk * 2 + tile: frame 2 tile 1 -> 3, frame 3 -> 4, 5
        self.assertIn("array 3-5: 3 of 6 tasks", run.stdout)
        calls = self.sbatch_calls()
        self.assertEqual(calls[1][-2:], ["2", "3"])  # stitch frames 2 and 3 only
        self.assertIn("--dependency=afterok:100", calls[1])

    def write_tile(self, path, window):
        """A file with the header a crop writes, the box as data window inside the whole 64x36
        display window: a rendered frame's dataWindow patched (the check reads the structure,
        which rows 0..35 keep, not the pixels)."""
        self.render("2", "tile-src.#.exr")
        data = bytearray(read(self.path("tile-src.2.exr"), "rb"))
        at = data.index(b"dataWindow\0box2i\0") + len(b"dataWindow\0box2i\0") + 4
        self.assertEqual(window[1::2], (0, 35))
        data[at:at + 16] = b"".join(v.to_bytes(4, "little", signed=True) for v in window)
        with open(path, "wb") as f:
            f.write(data)

    def test_refusals(self):
        cases = [
            (["--range", "1-4", "-o", "out/p.exr"], "need '#'"),
            (["--range", "4-1", "-o", "out/p.#.exr"], "before the first"),
            (["--range", "1-4", "-o", "out/p.#.exr", "--tiles", "2x"], "--tiles"),
            (["--range", "1-4", "-o", "out/p.#.exr", "--chunk", "0"], "--chunk"),
            (["--range", "1-4", "-o", "out/p.#.exr", "--tiles", "2x2", "--preview", "p.#.png"], "preview"),
            (["--range", "1-4", "-o", "out/p.#.exr", "missing.json"], "does not exist"),
        ]
        for args, message in cases:
            run = self.farm(*args)
            self.assertNotEqual(run.returncode, 0, args)
            self.assertIn(message, run.stdout, args)
        run = self.farm("--range", "1-4", "-o", "out/p.#.exr", extra=["--steps", "100000"])
        self.assertEqual(run.returncode, 1)
        self.assertIn("cloudrender refused", run.stdout)
        run = self.farm("--range", "1-4", "-o", "out/p.#.exr", extra=["--range", "3"])
        self.assertIn("cloudfarm sets it", run.stdout)
        run = self.farm("--range", "1-40", "-o", "out/p.##.exr", env={"FAKE_MAX_ARRAY": "8"})
        self.assertEqual(run.returncode, 1)
        self.assertIn("MaxArraySize (8)", run.stdout)
        self.assertEqual(self.farm("--range", "1-40", "--chunk", "5", "-o", "out/p.##.exr",
                                   env={"FAKE_MAX_ARRAY": "8"}).returncode, 0)
        # a resubmission while the job is still in the queue would render the same frames twice
        run = self.farm("--range", "1-4", "-o", "out/p.#.exr", "--resubmit", env={"FAKE_QUEUE": "77"})
        self.assertEqual(run.returncode, 1)
        self.assertIn("still queued or running", run.stdout)
        self.assertEqual(len(self.sbatch_calls()), 1)  # only the one that was allowed

    def test_dry_run_submits_nothing(self):
        run = self.farm("--range", "1-2", "-o", "out/p.#.exr", "--dry-run")
        self.assertEqual(run.returncode, 0, run.stdout)
        self.assertIn("#SBATCH --job-name=cloudfarm-p", run.stdout)
        self.assertIn("sbatch --parsable --array=0-1 ", run.stdout)
        self.assertEqual(self.sbatch_calls(), [])
        self.assertTrue(os.path.exists(self.path("out", "farm", "p", "render.sbatch")))


if __name__ == "__main__":
    CLOUDRENDER = os.path.abspath(sys.argv.pop(1))
    unittest.main(verbosity=2)
