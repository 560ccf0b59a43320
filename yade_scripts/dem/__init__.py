"""What every scene shares, one concern a module. Scene scripts import what they use by name.

They run inside YADE 2023.02a on Debian's system Python, so only the standard library, numpy and h5py
(Debian packages) are used. Units are SI throughout.

    cli            the scene's command line (parse_args)
    log            progress lines into the run's log
    packing_input  packings written by packing/ (centres, radii, GenGeo's bond list)
    beam_law       the study's beam (BrittleBeamPrms, Eq. 19): stiffnesses and strengths
    breakage       breaking rules besides YADE's own (Eq. 17, ESyS's) and what a broken bond becomes
    esys_model     ESyS-Particle's model in YADE (engine_model esys): beam, moments, MomentRule, contacts, walls, clamps
    materials      CohFrictMat of bonded particles, FrictMat of walls
    engines        engine lists, Python hooks, the study's viscous damping as drag engines
    bonding        bonding a packing and imposing the beam law on every bond
    bond_book      intact bonds, bond energies, energy released by broken bonds
    time_step      Eq. 21, YADE's P-wave estimate and the bonded network's bound
    records        a run's time series, written atomically as HDF5
    provenance     the attributes stored with every record
    energies       kinetic, wall and gravity energies and the energy balance
    watchdog       numerical blow-up detection
    stops          failure criteria
    run_loop       every time step of a scene, chunks between records, signals
    checkpoint     save and resume long runs
    loading        kinematic loading of walls
    nrot           non-rotational bonds (NRotBondPrms) of the stretching scene

Plain-Python pieces shared with analysis/ live beside this package: yade_scripts/bounds.py (stability
bounds) and yade_scripts/energy_imbalance.py.
"""
