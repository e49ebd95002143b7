"""Post-processing tools of concrete-dem: readers for LAMMPS output and analysis functions."""
