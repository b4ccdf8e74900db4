//! Plant model of the multi-vectored-propeller aerostat (Chen et al., 2022, sections 2-3).
