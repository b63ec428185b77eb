#pragma once
// Internal: the temporary files of write_file_atomically (src/io/atomic_file.cpp), shared with the
// output checks of src/io/output_path.cpp.

#include <string>

namespace certgrasp::detail {

/// Creates the temporary file write_file_atomically would create next to `target` (registered
/// for removal on a signal while it exists), then removes it. Returns 0 when that worked, else
/// the errno of the failure.
int try_temporary_next_to(const std::string& target);

}  // namespace certgrasp::detail
