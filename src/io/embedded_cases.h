// The cases/*.yaml files, embedded at build time by CMake (generated/embedded_cases.cpp).
#pragma once

namespace moldfill::io::embedded {

struct File {
  const char* name;           ///< file stem
  const unsigned char* text;  ///< the file's bytes, 0-terminated
};

/// Terminated by {nullptr, nullptr}.
extern const File case_files[];

}  // namespace moldfill::io::embedded
