# DDSA (SPEC section 5): interleaved square spirals, one per robot. The gap
# between neighbouring passes is the scenario setting searcher_gap.
name: DDSA
algorithm: ddsa
