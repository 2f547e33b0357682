# rcc_executive: filled in below
