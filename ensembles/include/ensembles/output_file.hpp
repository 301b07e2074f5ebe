#pragma once
/// Output files of the ensemble drivers: a folder checked before the work starts, and files that
/// appear complete or not at all (written beside, then renamed over the final name).

#include <functional>
#include <string>

namespace kirchhoff::ensembles {

/// Creates `folder` if needed and checks that a file can be written in it. Throws InvalidInput
/// naming `option` ("--out") when it cannot, so that a long run fails before it starts.
void prepare_output_folder(const std::string& folder, const std::string& option = "--out");

/// Writes `text` to `path` through a temporary file in the same folder and a rename.
/// Throws std::runtime_error naming the file when it cannot (a full disk included).
void write_file_atomically(const std::string& path, const std::string& text);

/// The same for a file made by a writer that takes a file name (a PNG by PLplot): `write` gets a
/// temporary name in the same folder, renamed to `path` when it returns.
void write_file_atomically(const std::string& path, const std::function<void(const std::string&)>& write);

}  // namespace kirchhoff::ensembles
