#pragma once
// The MPI context of a farm of runs (run_farm.hpp). MPI is optional at build time (CMake GRANUM_WITH_MPI): without
// it, or in a process not launched by mpirun, every function answers as a single rank (rank 0 of 1) and the
// barrier does nothing, so the callers have one code path.
//
// Only the commands that deal runs over ranks (`granum study run`, `granum trace`) open an MpiSession; the
// `granum run` processes a rank spawns never initialise MPI (and get an environment without the launcher's
// variables, so they cannot take themselves for ranks).
#include <functional>

#include "granum/export.hpp"

namespace granum::campaign {

GRANUM_API int mpi_rank();       // 0 without MPI
GRANUM_API int mpi_size();       // 1 without MPI
GRANUM_API bool mpi_primary();   // rank 0: the one that writes reports
// Waits until every rank got here. It polls (a non-blocking barrier and a short sleep) rather than spinning, so a
// rank that finished its share early does not take a core from the simulations still running beside it.
GRANUM_API void mpi_barrier();
GRANUM_API bool mpi_built();     // whether this Granum was built with MPI
// The size a launcher (mpirun, mpiexec, srun) announces in the environment: 0 when not launched by one.
GRANUM_API int mpi_launcher_size();

// Initialises MPI when the process was launched by mpirun (OMPI_COMM_WORLD_SIZE, PMI_SIZE or PMIX_RANK set) and
// finalises it when destroyed; a no-op otherwise. Throws ConfigError when launched by mpirun with several ranks
// but built without MPI (every rank would run every point into the same folder), or when the launcher's rank
// count disagrees with MPI's (an mpirun of another MPI library than the one Granum was built with).
class GRANUM_API MpiSession {
 public:
  MpiSession();
  ~MpiSession();
  MpiSession(const MpiSession&) = delete;
  MpiSession& operator=(const MpiSession&) = delete;

  bool active() const { return initialized_; }

  // Runs `body` and returns its exit code. With several ranks an exception is reported here and every rank is
  // aborted (MPI_Abort): a rank that stopped alone would leave the others waiting at a barrier forever. With one
  // rank the exception passes through unchanged.
  int guard(const std::function<int()>& body);

 private:
  [[noreturn]] void abort_all(int exit_code);
  bool initialized_ = false;
};

}  // namespace granum::campaign
