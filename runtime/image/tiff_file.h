#pragma once
// Baseline TIFF pictures written by the renderer itself: the common display (8-bit,
// 16-bit or float RGB, RGBA or A, the whole frame, to a .tif or .tiff name) needs no
// image process. Starting that process loads OpenImageIO and its ~300 libraries, about
// half a second of a 2-core machine, longer than rendering the demo frame.
#include <functional>
#include <string>

#include "image/image_writer_protocol.h"

namespace slvk::tiff_file {

// Whether `file` is such a picture (else the image process writes it).
bool writesNatively(const ImageFile& file);
// Whether a picture of this name can be (a .tif or .tiff).
bool nativeName(const std::string& path);
// Fills row y of the picture: width x channels values, as ImageFile::values holds them.
using RowSource = std::function<void(int y, float* row)>;
// Writes it uncompressed, row by row from `rows`, to a temporary file renamed over
// `file.path` when complete (a failed write leaves what was there); returns an error
// or "". No frame-sized buffer: fresh memory costs more than the conversion here.
std::string write(const ImageFile& file, const RowSource& rows);
// The same from `file.values`.
std::string write(const ImageFile& file);

}  // namespace slvk::tiff_file
