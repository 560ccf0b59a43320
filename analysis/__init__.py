"""Analysis of the YADE records: parsing, fits, tables and figures (runs in the workflow's venv)."""
