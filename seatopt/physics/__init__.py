"""The physics: units, pulses, force laws and the exact simulators.

Everything above it (the report's methods, the sizing solver, the studies) is built on
these modules, which import nothing outside this package: quantities and units
(:mod:`.units`), the exact and smooth primitives (:mod:`.backend`), crash pulses
(:mod:`.pulses`), static tests (:mod:`.statics`), seat force laws (:mod:`.seats`),
strength–frequency families (:mod:`.family`), the spine model (:mod:`.dri`), plausibility
of inputs (:mod:`.plausible`), the exact event-driven simulator (:mod:`.simulate`, its result in
:mod:`.trajectory`) and the compiled batch simulator (:mod:`.batch`).
"""
