"""The paper's experiments (§4.1), run through the real executive over LCM."""
