#include "granum/campaign/mpi_context.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>
#include <thread>

#include "granum/diagnostics.hpp"

#ifdef GRANUM_HAVE_MPI
// The C API only: the C++ bindings are deprecated and would drag their own headers (and warnings) in.
#ifndef OMPI_SKIP_MPICXX
#define OMPI_SKIP_MPICXX 1
#endif
#ifndef MPICH_SKIP_MPICXX
#define MPICH_SKIP_MPICXX 1
#endif
#include <mpi.h>
#endif

namespace granum::campaign {

namespace {

int env_int(const char* name) {
  const char* v = std::getenv(name);
  if (v == nullptr || *v == '\0') return -1;
  return std::atoi(v);
}

#ifdef GRANUM_HAVE_MPI
bool mpi_running() {
  int initialized = 0, finalized = 0;
  MPI_Initialized(&initialized);
  MPI_Finalized(&finalized);
  return initialized != 0 && finalized == 0;
}
#endif

// Exit codes of the granum CLI (framework/app/cli_common.hpp): 2 bad input, 3 runtime failure.
constexpr int kBadInputExit = 2;
constexpr int kRuntimeFailureExit = 3;

}  // namespace

int mpi_launcher_size() {
  // Open MPI's mpirun; MPICH/Hydra and Slurm (PMI-1/2); PMIx launchers announce a rank but no size.
  if (const int n = env_int("OMPI_COMM_WORLD_SIZE"); n > 0) return n;
  if (const int n = env_int("PMI_SIZE"); n > 0) return n;
  if (env_int("PMIX_RANK") >= 0) return 1;
  return 0;
}

bool mpi_built() {
#ifdef GRANUM_HAVE_MPI
  return true;
#else
  return false;
#endif
}

int mpi_rank() {
#ifdef GRANUM_HAVE_MPI
  if (!mpi_running()) return 0;
  int r = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
#else
  return 0;
#endif
}

int mpi_size() {
#ifdef GRANUM_HAVE_MPI
  if (!mpi_running()) return 1;
  int n = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
#else
  return 1;
#endif
}

bool mpi_primary() { return mpi_rank() == 0; }

void mpi_barrier() {
#ifdef GRANUM_HAVE_MPI
  if (mpi_size() <= 1) return;
  MPI_Request req = MPI_REQUEST_NULL;
  MPI_Ibarrier(MPI_COMM_WORLD, &req);
  int arrived = 0;
  for (;;) {
    MPI_Test(&req, &arrived, MPI_STATUS_IGNORE);
    if (arrived != 0) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
#endif
}

MpiSession::MpiSession() {
  const int launched = mpi_launcher_size();
  if (launched == 0) return;
#ifdef GRANUM_HAVE_MPI
  if (mpi_running()) return;  // someone else owns MPI in this process
  MPI_Init(nullptr, nullptr);
  initialized_ = true;
  int size = 1;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  if (launched > 1 && size != launched) {
    MPI_Finalize();
    initialized_ = false;
    throw ConfigError(SourceLocation{"mpirun", 0, 0}, "",
                      fmt::format("launched as one of {} ranks, but MPI sees {}: this mpirun belongs to another MPI "
                                  "library than the one Granum was built with",
                                  launched, size));
  }
#else
  if (launched > 1) {
    throw ConfigError(SourceLocation{"mpirun", 0, 0}, "",
                      fmt::format("launched by mpirun as one of {} ranks, but this Granum was built without MPI "
                                  "(GRANUM_WITH_MPI=OFF): every rank would run every point into the same folder; "
                                  "rebuild with MPI, or run it without mpirun",
                                  launched));
  }
#endif
}

MpiSession::~MpiSession() {
#ifdef GRANUM_HAVE_MPI
  if (initialized_ && mpi_running()) MPI_Finalize();
#endif
}

void MpiSession::abort_all(int exit_code) {
#ifdef GRANUM_HAVE_MPI
  if (mpi_running()) MPI_Abort(MPI_COMM_WORLD, exit_code);
#endif
  std::exit(exit_code);
}

int MpiSession::guard(const std::function<int()>& body) {
  if (mpi_size() <= 1) return body();
  try {
    return body();
  } catch (const ConfigError& e) {
    std::cerr << fmt::format("rank {}: ", mpi_rank()) << e.diagnostics().str() << std::flush;
    abort_all(kBadInputExit);
  } catch (const PluginError& e) {
    std::cerr << fmt::format("rank {}: error: {}\n", mpi_rank(), e.what()) << std::flush;
    abort_all(kBadInputExit);
  } catch (const std::exception& e) {
    std::cerr << fmt::format("rank {}: error: {}\n", mpi_rank(), e.what()) << std::flush;
    abort_all(kRuntimeFailureExit);
  }
}

}  // namespace granum::campaign
