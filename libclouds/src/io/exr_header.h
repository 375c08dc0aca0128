// A look at an EXR file's headers before OpenEXR reads them.
//
// OpenEXR 3.1 allocates what a header claims before it checks that the file holds it: a
// string attribute's length, a preview image's pixels, a chunk table as long as the data
// window has rows. A 700-byte file could make it allocate 2 GB (a fuzzed input did). This
// walks every attribute of every header (the layout of OpenEXR's "File Layout" document:
// name, type name, byte size, value) and refuses, naming the file, any claim the file cannot
// hold, before OpenEXR sees it.
#pragma once
#include <filesystem>

namespace clouds::io {

/// Throws clouds::Error "cannot read EXR '<path>': <why>" (or "cannot open ...") unless
///  - the file starts with the EXR magic number and its headers end inside it;
///  - every attribute's value fits in the bytes left in the file (a preview's pixels and a
///    string vector's strings in the attribute's own bytes);
///  - each part's data and display windows are 1 to INT_MAX pixels a side, the data window's
///    offset in the display window an int too, and the data window holds no more values
///    (pixels x channels) than io::checkDecodedSize allows for the file's size;
///  - each part's chunks (blocks of 1 to 256 lines, or tiles), which OpenEXR decodes in
///    buffers of a whole chunk, are bound as the data window is;
///  - each part's chunk table (one 8-byte offset per block of lines or tile of level 0, or
///    its chunkCount) fits in the file.
/// A file that passes may still be damaged: OpenEXR's own checks come next.
void checkExrHeaders(const std::filesystem::path& path);

}  // namespace clouds::io
