#pragma once
// What every fuzz target shares: copvk's readers take files, so each input is written to a
// file of a fixed name in a private folder (under /dev/shm where it exists) and read back from
// there. A copvk::Error is the expected answer to a bad input; anything else (a crash, a
// sanitizer report, another exception, a leak, libFuzzer's time and memory limits) is a
// finding.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>

namespace copvk::fuzz {

// The folder inputs are written to, made once per process.
const std::filesystem::path& work_folder();

// Writes the input to `name` in the work folder and returns its path.
std::filesystem::path write_input(const char* name, const std::uint8_t* data, std::size_t size);

// Runs `read`; a copvk::Error is swallowed, anything else escapes and aborts the fuzzer.
void expect_clean(const std::function<void()>& read);

}  // namespace copvk::fuzz
