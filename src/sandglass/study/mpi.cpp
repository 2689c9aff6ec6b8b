// MPI for the study: only the exchange of run results between ranks. Built with MPI when CMake
// finds it (SANDGLASS_HAVE_MPI); without it every function is the one-process identity.
#include <cstdlib>
#include <string>
#include <vector>

#include "sandglass/study/executor.hpp"

#ifdef SANDGLASS_HAVE_MPI
#include <mpi.h>
#endif

namespace sg::study {

#ifdef SANDGLASS_HAVE_MPI
namespace {
bool g_mpi = false;
}

bool init_mpi_if_launched() {
  // Open MPI, MPICH and PMIx launchers set these; a plain start never initialises MPI
  const bool launched =
      std::getenv("OMPI_COMM_WORLD_SIZE") || std::getenv("PMI_SIZE") || std::getenv("PMIX_RANK");
  if (!launched) return false;
  int ok = 0;
  MPI_Initialized(&ok);
  if (!ok) MPI_Init(nullptr, nullptr);
  g_mpi = true;
  return true;
}

void finalize_mpi() {
  if (!g_mpi) return;
  int done = 0;
  MPI_Finalized(&done);
  if (!done) MPI_Finalize();
  g_mpi = false;
}

int mpi_rank() {
  int r = 0;
  if (g_mpi) MPI_Comm_rank(MPI_COMM_WORLD, &r);
  return r;
}

int mpi_size() {
  int n = 1;
  if (g_mpi) MPI_Comm_size(MPI_COMM_WORLD, &n);
  return n;
}

std::vector<std::string> allgather_strings(const std::string& mine) {
  if (!g_mpi) return {mine};
  const int n = mpi_size();
  int len = static_cast<int>(mine.size());
  std::vector<int> lens(static_cast<size_t>(n)), offs(static_cast<size_t>(n));
  MPI_Allgather(&len, 1, MPI_INT, lens.data(), 1, MPI_INT, MPI_COMM_WORLD);
  int total = 0;
  for (int k = 0; k < n; ++k) {
    offs[static_cast<size_t>(k)] = total;
    total += lens[static_cast<size_t>(k)];
  }
  std::string all(static_cast<size_t>(total), '\0');
  MPI_Allgatherv(mine.data(), len, MPI_CHAR, all.data(), lens.data(), offs.data(), MPI_CHAR,
                 MPI_COMM_WORLD);
  std::vector<std::string> out;
  for (int k = 0; k < n; ++k)
    out.push_back(all.substr(static_cast<size_t>(offs[static_cast<size_t>(k)]),
                             static_cast<size_t>(lens[static_cast<size_t>(k)])));
  return out;
}
#else
bool init_mpi_if_launched() {
  return false;
}
void finalize_mpi() {}
int mpi_rank() {
  return 0;
}
int mpi_size() {
  return 1;
}
std::vector<std::string> allgather_strings(const std::string& mine) {
  return {mine};
}
#endif

}  // namespace sg::study
