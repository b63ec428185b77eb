#pragma once
// An std::istream over bytes already in memory, without copying them: what the readers hand
// CGAL after reading a file once (io/input_bytes.hpp). Seekable, as CGAL's STL reader needs
// (internal to the library).

#include <string_view>

#include <boost/iostreams/device/array.hpp>
#include <boost/iostreams/stream.hpp>

namespace certgrasp::internal {

/// Reads `bytes` (which must outlive the stream).
class BufferStream : public boost::iostreams::stream<boost::iostreams::array_source> {
public:
  explicit BufferStream(std::string_view bytes)
      : boost::iostreams::stream<boost::iostreams::array_source>(bytes.data(), bytes.size()) {}
};

}  // namespace certgrasp::internal
