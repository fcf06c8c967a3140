"""gasviz: scenes of a hard-disc gas, recorded for the rerun viewer."""
