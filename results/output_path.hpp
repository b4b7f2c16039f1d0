// Every output path is checked before any work, by this one function, for
// run and merge (a results folder) and report (the HTML file and the PDF,
// checked by the command: the report library does not depend on results/;
// the Markdown and figure folder go beside the HTML): a failure to write is then
// bad input named up front (exit 2), not a half-done job that blames a
// temporary path (exit 3).
#pragma once

#include <filesystem>

namespace hst {

enum class OutputKind { kFolder, kFile };

// Throws ConfigError naming `path` unless it can be written: an existing
// target of the right kind (a folder, or a file that is not a folder), and a
// file created and removed in the folder that will hold it (the target
// folder, or the nearest existing one above it: missing folders are made
// later by the writer).
void check_output_path(const std::filesystem::path& path, OutputKind kind);

}  // namespace hst
