// Filled in below (target tests).
