// What the CLI tests share: reading and writing files, and running the built `tdb` in a folder with its
// exit status, stdout and stderr.
#ifndef TDB_TESTS_CLI_CLI_TEST_SUPPORT_H_
#define TDB_TESTS_CLI_CLI_TEST_SUPPORT_H_

#include <fcntl.h>
#include <spawn.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

extern char** environ;

namespace tdb_test {

inline const std::string kTdb = TDB_BINARY_DIR "/bin/tdb";

inline std::string Read(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline void Write(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// the paper's model sections (studies/paper_3000rpm.yaml) as an optimize study named `name`, with `section` (the
// optimize section's text) appended
inline std::string PaperOptimizeStudy(const std::string& name, const std::string& section) {
  std::string text = Read(TDB_SOURCE_DIR "/studies/paper_3000rpm.yaml");
  text = std::regex_replace(text, std::regex("\n  name: [^\n]*"), "\n  name: " + name);
  text = std::regex_replace(text, std::regex("\n  kind: simulate"), "\n  kind: optimize");
  return text + "\n" + section;
}

// shell-quoted, so that arguments with spaces ("0.3 mm") arrive as one argument
inline std::string Quote(const std::string& argument) {
  std::string quoted = "'";
  for (char c : argument) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

struct Outcome {
  int status = -1;
  std::string out;
  std::string err;
};

// runs `PROGRAM ARGS...` in `folder`
inline Outcome RunProgram(const std::filesystem::path& folder, const std::string& program,
                          const std::vector<std::string>& args) {
  std::string command = "cd " + Quote(folder.string()) + " && " + Quote(program);
  for (const std::string& arg : args) command += " " + Quote(arg);
  command += " 2>" + Quote((folder / ".stderr").string());
  Outcome outcome;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return outcome;
  char buffer[4096];
  for (std::size_t n; (n = fread(buffer, 1, sizeof buffer, pipe)) > 0;) outcome.out.append(buffer, n);
  const int status = pclose(pipe);
  outcome.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  outcome.err = Read(folder / ".stderr");
  std::filesystem::remove(folder / ".stderr");
  return outcome;
}

// runs `tdb ARGS...` (the one just built) in `folder`
inline Outcome RunTdb(const std::filesystem::path& folder, const std::vector<std::string>& args) {
  return RunProgram(folder, kTdb, args);
}

// Starts `args` (args[0] the program's path) without waiting for it, stdout to /dev/null and stderr to
// `output`; its pid, or -1.
inline pid_t Spawn(const std::vector<std::string>& args, const std::filesystem::path& output) {
  std::vector<char*> argv;
  for (const std::string& arg : args) argv.push_back(const_cast<char*>(arg.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, output.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  pid_t pid = -1;
  if (posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&actions);
  return pid;
}

// A test with a fresh folder of its own (dir_, removed afterwards) and `tdb` run in it.
class FolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pattern = (std::filesystem::temp_directory_path() / "tdb_cli_test.XXXXXX").string();
    ASSERT_NE(mkdtemp(pattern.data()), nullptr);
    dir_ = pattern;
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  Outcome Tdb(const std::vector<std::string>& args) { return RunTdb(dir_, args); }

  std::filesystem::path dir_;
};

}  // namespace tdb_test

#endif  // TDB_TESTS_CLI_CLI_TEST_SUPPORT_H_
