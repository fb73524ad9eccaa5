#pragma once
// Crash-safe file output: write to a temporary name beside the target, fsync, rename, fsync the
// directory. A reader never sees a half-written file.
#include <cstdint>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "core/limits.h"

namespace sixpack::core {

// Calls write(stream) on a temp file, then atomically replaces `path`. Creates parent folders.
void write_file_atomic(const std::string& path, const std::function<void(std::ostream&)>& write);
void write_text_atomic(const std::string& path, const std::string& text);
void write_bytes_atomic(const std::string& path, const std::vector<uint8_t>& bytes);

// A temporary name beside `target`, TARGET.tmp.PID.N, unique in the process: the writers' own.
std::string temp_path(const std::string& target);
// Whether the file name `name` has that form; its PID then.
bool temp_name_pid(const std::string& name, int& pid);

// The whitespace-separated numbers of `text`; a token that is not a number is an Error
// "WHERE: 'token' is not a number".
std::vector<double> parse_numbers(const std::string& text, const std::string& where);

// FNV-1a 64 of `text` as 16 hex digits: a stable fingerprint of settings written as text.
std::string fnv1a_hex(const std::string& text);

// Reads a whole file; a missing or unreadable file, a directory, or one of more than `max_bytes`
// is an Error naming it.
std::string read_text(const std::string& path, uint64_t max_bytes = limits::kFileBytes);
std::vector<uint8_t> read_bytes(const std::string& path, uint64_t max_bytes = limits::kFileBytes);

}  // namespace sixpack::core
