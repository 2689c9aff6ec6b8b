#pragma once
// Child processes: the one way the engine starts another program (a study's runs of the engine,
// the plotting scripts of run/plot.hpp). fork + exec of an argument list, no shell.
#include <sys/types.h>

#include <string>
#include <vector>

namespace sg {

// Start args (args[0] a path: no PATH search). The child's stdout goes to out_fd (or, when
// out_fd < 0, to the log), its stderr to the log file, its stdin is /dev/null; it is sent SIGTERM
// when this process dies (kill -9 of a study leaves no orphan running). An args[0] that cannot
// be started ends the child with exit code 127 ("cannot start ..." in the log). Throws RunError
// when fork fails.
pid_t spawn(const std::vector<std::string>& args, const std::string& log, int out_fd = -1);

// The exit code a waitpid status stands for: the code, 128 + the signal that ended it, else 1.
int exit_code(int status);

// Wait for the child pid to end (through EINTR); its exit_code.
int wait_child(pid_t pid);

// The last non-empty line of a text file (a child's log): why it failed. A line over 300
// characters keeps its start, which says where and what.
std::string last_line(const std::string& path);

}  // namespace sg
