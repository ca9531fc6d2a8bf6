# lib/conformal: controllable conformal maps (thesis chapter 4), beside lib/planar whose cage,
# boundary samples and triangulation it shares.
deform_module(conformal DEPS deform_core deform_planar)
