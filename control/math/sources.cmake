# control/math is header-only: fixed-size types and inline kernels.
