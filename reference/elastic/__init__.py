"""Elastic references for the pavement (issue 15), independent of the DEM code: `layered` (strip loads on bonded
elastic layers in plane strain, by Fourier modes: a Fourier integral for infinite layers, a series for a box with
side rollers) and `fem` (the same box by quadratic finite elements with scikit-fem). See README.md beside this."""
