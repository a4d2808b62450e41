/// Vector operations for the short states CVODE integrates here (2 to 5 entries), installed in a
/// serial N_Vector's operation table before CVODE clones it: on such vectors the library's serial
/// operations cost ~100 instructions per call in dispatch and special-case helpers, about 40 % of
/// a slide's integration. Each computes exactly what the serial one does, special cases included
/// (a x + b y is formed as a (x + y) where a == b, as a (x - y) where a == -b, unless a or b is
/// +-1; norms sum in index order), so every result is bit-identical to the serial vector's.
/// The fused and array operations CVODE uses (linear combination, scale-add-multi) are installed
/// as the same loops the library's generic fallbacks run.
#pragma once
#include <nvector/nvector_serial.h>

namespace vibrocoat::hybrid::cvode {

/// Replaces the arithmetic operations of the serial vector v (and of every clone made from it
/// afterwards) by the short-vector loops above.
void use_short_vector_ops(N_Vector v);

}  // namespace vibrocoat::hybrid::cvode
