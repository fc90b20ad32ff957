#ifndef perideal_time_integration_stop_request_h
#define perideal_time_integration_stop_request_h

namespace perideal
{
  namespace TimeIntegration
  {
    /**
     * SIGTERM and SIGINT as a request to stop: the handler only records
     * the signal; the time loop agrees on it across processes at the next
     * step boundary, writes a checkpoint and ends the run. A second
     * signal ends the process at once (exit code 128 + signal).
     */
    namespace StopRequest
    {
      /** Install the handlers. The executable does before its libraries'
       * initialisers run, and again after MPI_Init, which resets SIGTERM
       * to its default action. A signal while the dynamic loader maps the
       * libraries (the first 0.2 s of a process here) still ends the
       * process with 128 + signal, before anything is written. */
      void
      install();

      /** The signal received, or 0. */
      int
      pending();
    } // namespace StopRequest
  }   // namespace TimeIntegration
} // namespace perideal

#endif
