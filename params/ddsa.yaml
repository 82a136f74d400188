# DDSA (docs/model.md, "DDSA"): interleaved square spirals, one per robot,
# with the motion settings of DDSA-ARGoS's experiments.
name: DDSA
algorithm: ddsa
searcher_gap: 0.18        # m between neighbouring passes, and one spiral step
circuits: 5               # spiral circuits before a robot stops
ticks_per_second: 32      # DDSA-ARGoS's clock; replaces the scenario's for DDSA runs
arrival_tolerance: 0.01   # m: its 1 cm tolerance needs drive steps under 1 cm
heading_tolerance: 0.05   # rad
