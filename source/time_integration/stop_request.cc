#include <perideal/time_integration/stop_request.h>

#include <unistd.h>

#include <csignal>

namespace perideal
{
  namespace TimeIntegration
  {
    namespace StopRequest
    {
      namespace
      {
        volatile std::sig_atomic_t received = 0;

        extern "C" void
        handle(int signal)
        {
          // Only async-signal-safe calls here.
          if (received != 0)
            _exit(128 + signal);
          received = signal;
        }
      } // namespace



      void
      install()
      {
        struct sigaction action = {};
        action.sa_handler       = handle;
        sigemptyset(&action.sa_mask);
        // Interrupted system calls (MPI waits, writes) resume.
        action.sa_flags = SA_RESTART;
        sigaction(SIGTERM, &action, nullptr);
        sigaction(SIGINT, &action, nullptr);
      }



      int
      pending()
      {
        return received;
      }
    } // namespace StopRequest
  }   // namespace TimeIntegration
} // namespace perideal
