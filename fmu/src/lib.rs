//! FMI 2.0 co-simulation layer shared by the aerostat FMUs.
