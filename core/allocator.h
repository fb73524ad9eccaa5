#pragma once
// glibc returns every freed block above the mmap threshold (128 KiB) to the kernel and re-faults
// it on the next allocation; activations, im2col buffers and llvmpipe's per-draw buffers are all
// that large, which costs about 3x in the network and the renderer. Raising the thresholds once
// at start-up keeps them in the heap.
namespace sixpack::core {

// Idempotent; call first thing in main() (the CLI, benchmarks, tests that train).
void tune_allocator();

}  // namespace sixpack::core
