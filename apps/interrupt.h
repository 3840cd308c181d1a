// Clean stops of the long subcommands (capfit fit, capfit sweep) on SIGINT or SIGTERM: the handler
// only sets a flag (async-signal-safe); the batch polls it between capsules or branches, and the
// fits and solves poll it inside their loops (FitOptions::stop, CapsuleSolverOptions::stop), so
// what is finished is written and the command exits with kInterrupted. A second SIGINT or
// SIGTERM terminates at once (the default action), for a user who will not wait.
#ifndef CAPFIT_APPS_INTERRUPT_H_
#define CAPFIT_APPS_INTERRUPT_H_

// Installs the handlers (once per process).
void InstallInterruptHandlers();
// True once SIGINT or SIGTERM has arrived; safe from any thread.
bool Interrupted();

#endif  // CAPFIT_APPS_INTERRUPT_H_
