// TIFF through libtiff, for aerial tiles (NEON's and DeepForest's are GeoTIFFs; their
// georeferencing tags are ignored). Internal to image_codec.cc.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "thicket/core/image_io.h"

namespace thicket::core::detail {

// Whether `bytes` start as a TIFF file does (II*\0 or MM\0*, classic or BigTIFF).
bool looks_like_tiff(const std::string& bytes);

// The first image of a TIFF file, through TIFFReadRGBAImage (any photometric, bit depth,
// compression and strip or tile layout libtiff can turn into 8-bit RGBA; colours under a
// partial alpha come premultiplied by it): BGR, grey (OpenCV's BGR2GRAY) or, for kUnchanged,
// BGRA when the file has alpha, else BGR. Throws InputError naming `path` with libtiff's
// message when it cannot, or when a side exceeds `max_side_px`.
cv::Mat decode_tiff(const std::string& bytes, const std::string& path, ImageMode mode,
                    long long max_side_px);

}  // namespace thicket::core::detail
