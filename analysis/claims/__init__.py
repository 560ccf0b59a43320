"""The study's claims, judged on our runs: one record type, one module per scene, one function per claim.

    record      Claim and Decision (the numbers that decided a verdict, and the claim's rule on them); the claims
                table's columns, its CSV and Markdown writer, the further tiers' verdict columns
    uniaxial, brazilian, stretching, calving
                each claim of the scene as one short function on analysis/claim_stats.py; `claims(...)` lists them
    summary     every scene's verdicts in one table (results/tables/claims_summary.csv|md), counted per scene
    power       what would decide each undecided claim: the smallest design (seeds per case, points over the study's
                range) that decides it in 90 % of draws from the measured scatter, and its cost
"""
