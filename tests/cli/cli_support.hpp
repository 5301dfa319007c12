// Helpers of the command-line tests: run the real `cemcd` binary (CEMCD_EXE)
// in a fresh temporary folder and read what it wrote.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace cemcd::test {

// A fresh folder under the system temp dir, removed (with its content) at the end.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

struct RunResult {
  int status = -1;   // exit status
  std::string out;   // stdout
  std::string err;   // stderr
  std::vector<std::string> err_lines() const;
};

// Runs `cemcd ARGS...` (each argument shell-quoted); stdout and stderr are
// captured through files in `scratch`.
RunResult run_cemcd(const std::vector<std::string>& args, const std::filesystem::path& scratch);
// `cemcd run CASE --out OUT EXTRA...`, asserting exit status 0 (stderr shown if not).
void run_ok(const std::filesystem::path& case_file, const std::filesystem::path& out,
            const std::filesystem::path& scratch, const std::vector<std::string>& extra = {});

std::string read_text(const std::filesystem::path& file);
void write_text(const std::filesystem::path& file, const std::string& text);
std::vector<std::string> lines_of(const std::string& text);
std::vector<std::string> split_csv(const std::string& line);
// A CSV cell as a number; a test failure if the whole cell is not one.
double number(const std::string& cell);
// A case file of tests/cli/cases.
std::filesystem::path case_path(const std::string& name);
// Sorted names of the entries of a folder (empty if it does not exist).
std::vector<std::string> entries(const std::filesystem::path& dir);

}  // namespace cemcd::test
