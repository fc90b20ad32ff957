#include <perideal/app/application.h>
#include <perideal/time_integration/stop_request.h>

#include "build_revision.h"
#include <unistd.h>

#include <csignal>
#include <cstddef>
#include <cstdlib>
#include <cstring>

namespace
{
  /**
   * DEAL_II_NUM_THREADS, if set, must be a whole number from 1 to 100000.
   * deal.II reads it while its library is loaded, before main(), and
   * aborts with a backtrace on 0 or on text (and takes -3 as no limit):
   * this check runs before that, from the executable's pre-initialisation
   * array, where only C calls are safe. One line from the first process
   * (Open MPI names the rank in the environment), exit code 1.
   */
  /** The value of the variable @p name in @p env (getenv() does not
   * work yet here), or nullptr. */
  const char *
  variable(char **env, const char *name)
  {
    const std::size_t length = std::strlen(name);
    for (char **e = env; e != nullptr && *e != nullptr; ++e)
      if (std::strncmp(*e, name, length) == 0 && (*e)[length] == '=')
        return *e + length + 1;
    return nullptr;
  }

  void
  check_thread_variable(int, char **, char **env)
  {
    const char *value = variable(env, "DEAL_II_NUM_THREADS");
    if (value == nullptr)
      return;
    char      *end = nullptr;
    const long n   = std::strtol(value, &end, 10);
    while (end != nullptr && (*end == ' ' || *end == '\t'))
      ++end;
    if (end != value && end != nullptr && *end == '\0' && n >= 1 && n <= 100000)
      return;
    const char *rank = variable(env, "OMPI_COMM_WORLD_RANK");
    if (rank == nullptr || std::strcmp(rank, "0") == 0)
      {
        const char *parts[] = {
          "perideal: error: environment variable DEAL_II_NUM_THREADS = '",
          value,
          "': the number of threads per process must be a whole number from "
          "1 to 100000 (unset: every core)\n"};
        for (const char *part : parts)
          if (::write(2, part, std::strlen(part)) < 0)
            break;
      }
    ::_exit(1);
  }

  /**
   * Before the libraries' initialisers and MPI's start (0.3 s on one
   * process here): a SIGTERM or SIGINT from the first instant is a
   * request to stop, acted on once the set-up can (exit code 3), not
   * the default ending with 128 + signal.
   */
  void
  preinit(int argc, char **argv, char **env)
  {
    perideal::TimeIntegration::StopRequest::install();
    // A file that reaches the file size limit (ulimit -f) fails with
    // EFBIG, which the writers report, instead of killing the process.
    std::signal(SIGXFSZ, SIG_IGN);
    check_thread_variable(argc, argv, env);
  }

  __attribute__((section(".preinit_array"),
                 used)) void (*const preinit_entry)(int,
                                                    char **,
                                                    char **) = &preinit;
} // namespace

int
main(int argc, char **argv)
{
  return perideal::App::main(argc, argv, PERIDEAL_BUILD_REVISION);
}
