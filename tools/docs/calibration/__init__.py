"""docs/calibration.md: the worked example of `pam rig`, `pam fit` and `pam scan
--uncertainty`, and the model-form study (how far a coarse model fitted to the fullest
physics can be trusted), measured into docs/figures/calibration/ and rendered from
there."""
