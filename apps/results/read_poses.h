#pragma once
// Reading a run's poses.json back (docs/format.md, "Outputs") against the bundle it was made
// from, for `copvk eval`.
#include <filesystem>
#include <string>
#include <vector>

#include "hit/bundle.h"
#include "results/poses_file.h"

namespace copvk::results {

// One record per frame of the bundle's segments, in the order of bundle.frames. Every problem
// (the file, the JSON path, what was expected) is reported at once in a copvk::Error
// (InvalidInput): a format version other than 1, a missing or malformed member, a frame the
// bundle lacks or that lies outside its record's segment, a duplicate, a frame of a segment
// with no record, and poses made from another bundle than the one of `bundle_sha256`
// (hit::bundle_sha256). A file without "bundle" (from a copvk before 1.1) adds a warning.
std::vector<cop::FramePose> read_poses_json(const std::filesystem::path& file,
                                            const hit::Bundle& bundle,
                                            const std::string& bundle_sha256,
                                            std::vector<std::string>& warnings);

}  // namespace copvk::results
