// Runs perideal on many parameter files, each in its own forked process.
//
// Starting the perideal executable costs about 0.45 s before main(): the
// dynamic loader resolves some 320,000 symbol relocations of deal.II,
// Trilinos and the other 200 shared libraries. This runner pays that once:
// it loads the same libraries, does nothing else (no MPI, no threads),
// and forks one child per case, which calls perideal::App::main on the
// case's file exactly as the executable's main() does and exits with its
// return value. A crash, an abort or a hang in a child is seen as in a
// process of its own: a signal in the wait status, or no end within the
// time bound (the child's process group is then killed).
//
// Usage: fork_runner [--exec PROGRAM] --jobs J --timeout SECONDS DIR...
//
// Each DIR holds case.prm; the child runs in DIR with its standard output
// and error in DIR/stdout and DIR/stderr, and the runner writes DIR/result:
// "exit N SECONDS", "signal N SECONDS" or "timeout SECONDS". With --exec,
// the child runs "PROGRAM case.prm" instead (the fuzz test's checker uses
// it with stand-ins that crash or hang).

#include <perideal/app/application.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <fstream>
#include <iostream>
#include <map>
#include <string>
#include <thread>
#include <vector>

namespace
{
  using Clock = std::chrono::steady_clock;

  struct Running
  {
    std::string       dir;
    Clock::time_point start;
  };

  [[noreturn]] void
  run_child(const std::string &dir, const std::string &program)
  {
    // Own process group, so that a timeout kills everything it started.
    setpgid(0, 0);
    if (chdir(dir.c_str()) != 0)
      _exit(125);
    const int out = open("stdout", O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = open("stderr", O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (out < 0 || err < 0 || dup2(out, 1) < 0 || dup2(err, 2) < 0)
      _exit(125);
    close(out);
    close(err);
    // Open MPI's session directory inside the case: isolated singletons
    // share one job id, and two of them writing HDF5 at once would collide
    // in its shared-file-pointer files.
    setenv("OMPI_MCA_orte_tmpdir_base", dir.c_str(), 1);
    if (!program.empty())
      {
        execl(program.c_str(), program.c_str(), "case.prm", (char *)nullptr);
        _exit(126);
      }
    char  name[] = "perideal";
    char  file[] = "case.prm";
    char *argv[] = {name, file, nullptr};
    // std::exit, as a return from main() would: streams are flushed and
    // static objects destroyed.
    std::exit(perideal::App::main(2, argv));
  }

  void
  write_result(const std::string &dir, const std::string &what, double seconds)
  {
    std::ofstream result(dir + "/result");
    result << what << ' ' << seconds << '\n';
  }
} // namespace



int
main(int argc, char **argv)
{
  std::string             program;
  unsigned int            jobs    = 2;
  double                  timeout = 20;
  std::deque<std::string> pending;
  for (int a = 1; a < argc; ++a)
    {
      const std::string arg = argv[a];
      if ((arg == "--exec" || arg == "--jobs" || arg == "--timeout") &&
          a + 1 < argc)
        {
          const std::string value = argv[++a];
          if (arg == "--exec")
            program = value;
          else if (arg == "--jobs")
            jobs = std::max(1, std::atoi(value.c_str()));
          else
            timeout = std::atof(value.c_str());
        }
      else if (!arg.empty() && arg[0] != '-')
        pending.push_back(arg);
      else
        {
          std::cerr << "usage: fork_runner [--exec PROGRAM] --jobs J "
                       "--timeout SECONDS DIR...\n";
          return 1;
        }
    }

  std::map<pid_t, Running> running;
  while (!pending.empty() || !running.empty())
    {
      while (!pending.empty() && running.size() < jobs)
        {
          std::cout.flush();
          std::cerr.flush();
          const pid_t pid = fork();
          if (pid < 0)
            {
              std::perror("fork_runner: fork");
              return 1;
            }
          if (pid == 0)
            run_child(pending.front(), program);
          setpgid(pid, pid); // also here: no race with the kill below
          running[pid] = {pending.front(), Clock::now()};
          pending.pop_front();
        }

      int         status = 0;
      const pid_t done   = waitpid(-1, &status, WNOHANG);
      if (done > 0)
        {
          const auto it = running.find(done);
          if (it == running.end())
            continue;
          const double seconds =
            std::chrono::duration<double>(Clock::now() - it->second.start)
              .count();
          if (WIFEXITED(status))
            write_result(it->second.dir,
                         "exit " + std::to_string(WEXITSTATUS(status)),
                         seconds);
          else if (WIFSIGNALED(status))
            write_result(it->second.dir,
                         "signal " + std::to_string(WTERMSIG(status)),
                         seconds);
          // Anything the case left running in its group goes with it.
          kill(-done, SIGKILL);
          running.erase(it);
          continue;
        }

      const Clock::time_point now = Clock::now();
      for (auto it = running.begin(); it != running.end();)
        {
          const double seconds =
            std::chrono::duration<double>(now - it->second.start).count();
          if (seconds > timeout)
            {
              kill(-it->first, SIGKILL);
              waitpid(it->first, &status, 0);
              write_result(it->second.dir, "timeout", seconds);
              it = running.erase(it);
            }
          else
            ++it;
        }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  return 0;
}
