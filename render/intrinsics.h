// <immintrin.h> with GCC 12's false -Wuninitialized warnings about the AVX-512
// intrinsics' undefined start values silenced (GCC bug 105593). Include it
// before any other header that pulls in the intrinsics (Eigen does).
#pragma once

#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
