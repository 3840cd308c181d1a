// The exit codes of every capfit subcommand (README, "The command line").
#ifndef CAPFIT_APPS_EXIT_CODES_H_
#define CAPFIT_APPS_EXIT_CODES_H_

enum ExitCode {
  kOk = 0,
  kUsage = 2,          // invalid command line or parameter
  kNotConverged = 3,   // a solver or fit did not converge
  kIoError = 4,        // an input file could not be read (or does not exist) or an output file
                       // written
  kNoSteadyState = 5,  // the capsule keeps elongating
  kInvalidData = 6,    // a manifest or profile file is invalid
  kNotBuilt = 7,       // the subcommand needs what this build was configured without (capfit
                       // extract without OpenCV)
  kInterrupted = 130   // stopped by SIGINT or SIGTERM after writing what was finished (128 + 2,
                       // as shells report a SIGINT)
};

#endif  // CAPFIT_APPS_EXIT_CODES_H_
