# Run as `cmake -DDIR=<generated cpp dir> -P RccLcmPatch.cmake` after lcm-gen: hardens the
# generated C++ decoders against a string length field below 1 (LCM encodes a string's length with
# its terminating NUL, so a valid one is >= 1). Unpatched, lcm-gen 1.5's decoder does
# `assign(buf, len - 1)`: len 0 or negative throws std::length_error, and INT32_MIN overflows
# (undefined) and, wrapped, reads 2 GB past the buffer (found by tests/fuzz/fuzz_command_admission).
file(GLOB _headers ${DIR}/rcc/*.hpp)
foreach(_header ${_headers})
  file(READ ${_header} _text)
  string(REGEX REPLACE "if\\(__([A-Za-z0-9_]+)_len__ > maxlen - pos\\) return -1;"
         "if(__\\1_len__ < 1 || __\\1_len__ > maxlen - pos) return -1;  /* RccLcmPatch */" _patched "${_text}")
  if(NOT _patched STREQUAL _text)
    file(WRITE ${_header} "${_patched}")
  endif()
endforeach()
