/* integrator_vector.h - compiled vector kernels for the solver's state
 * (private to integrator_sundials.c). See integrator_vector.c for why. */
#ifndef TOW_INTEGRATOR_VECTOR_H
#define TOW_INTEGRATOR_VECTOR_H

#include <nvector/nvector_serial.h>

/* Replace the hot operations of a serial vector (and of every vector later
 * cloned from it) by kernels that compute the same values, bit for bit.
 * Call before the solver clones the vector. Returns 0, or -1 when v has no
 * operations table. */
int tow_vector_use_fast_kernels(N_Vector v);

#endif
