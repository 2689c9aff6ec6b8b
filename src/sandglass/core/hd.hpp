#pragma once
// SG_HD marks functions that must compile for both the host and a CUDA device, so the contact
// laws can be shared by the CPU loop and a later GPU kernel.
#if defined(__CUDACC__)
#define SG_HD __host__ __device__
#else
#define SG_HD
#endif
