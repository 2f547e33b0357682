"""The paper's experiments, run through the real executive over LCM: Tables I and II (§4.1,
beam_carry), Table III (§4.2, alignment_trials) and the analogues of Figures 5-8 (figures)."""
