/* PDFRAC: small MPI helpers shared by the styles. */
#ifndef PDFRAC_MPI_H
#define PDFRAC_MPI_H

#include <mpi.h>
#include <vector>

namespace pdfrac {

// every rank's values, concatenated in rank order, on every rank
inline std::vector<double> gather_on_all(MPI_Comm comm, const std::vector<double> &mine)
{
  int nprocs;
  MPI_Comm_size(comm, &nprocs);
  int nsend = (int) mine.size();
  std::vector<int> counts(nprocs), displs(nprocs, 0);
  MPI_Allgather(&nsend, 1, MPI_INT, counts.data(), 1, MPI_INT, comm);
  for (int p = 1; p < nprocs; p++) displs[p] = displs[p - 1] + counts[p - 1];
  std::vector<double> all(displs[nprocs - 1] + counts[nprocs - 1]);
  MPI_Allgatherv(mine.data(), nsend, MPI_DOUBLE, all.data(), counts.data(), displs.data(),
                 MPI_DOUBLE, comm);
  return all;
}

}    // namespace pdfrac

#endif
