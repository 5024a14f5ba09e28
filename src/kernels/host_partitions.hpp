// Host partitions for batched ensembles (docs/batch.md "Host partitions"):
// on the OpenMP back-end a batch of K cases runs as P sub-batches, each on
// its own partition of the threads, so that each core keeps its cases'
// fields in its own cache; a device back-end runs one batch whose launches
// cover all K. No Kokkos here: the driver includes it.
#pragma once
#include <functional>

namespace osprey {

// Partitions a batch of `cases` cases is split over: min(threads, cases) on
// the OpenMP back-end of Kokkos 3 (OpenMP::partition_master) when the batch
// runs on one rank, 1 otherwise (devices, Serial, Kokkos 4, which has no
// partition_master). OSPREY_BATCH_PARTITIONS=N caps it (1: one batch).
int batch_partitions(int cases);

// Runs f(p) for p = 0 .. n-1, concurrently on n partitions of the OpenMP
// threads (threads / n each; partition 0 on the calling thread), or one after
// another where partitions cannot be made (as batch_partitions, or n above the
// thread count). Every partition runs to its end; the
// first exception is rethrown afterwards. Inside f, par:: answers as one rank
// (the batch's ranks are one) and the flow kernels see the partition's threads.
void run_host_partitions(int n, const std::function<void(int)>& f);

// Runs f on the calling thread as a partition of one thread where partitions
// can be made (else as is): a run beside partitioned batches sums its
// reductions as they do, so it equals its run on one thread bit for bit.
void run_on_one_thread(const std::function<void()>& f);

}  // namespace osprey
