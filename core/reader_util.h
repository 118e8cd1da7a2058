// Checks and naming shared by the TRC and CSV readers.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace gapless::reader {

// "" when frames x markers x 3 doubles are justified by an input of `bytes`
// bytes, else an error naming `line` (the widest row). A dense file has at
// least one byte per cell; only ragged rows (one long row, many short ones)
// can ask for far more, and that must not become a huge allocation.
std::string check_size(std::size_t frames, std::size_t markers, std::size_t bytes,
                       std::size_t line);

// Names empty entries "Unnamed_<n>" (n = 1-based marker number, as in the X<n>
// labels of a TRC) and makes duplicates unique by appending "_2", "_3", ...
// with a warning: real Vicon/EVaRT exports do contain duplicate labels, and
// refusing them would refuse real data. The file's own header is still
// written back verbatim.
void name_markers(std::vector<std::string>& names, std::vector<std::string>& warnings);

}  // namespace gapless::reader
