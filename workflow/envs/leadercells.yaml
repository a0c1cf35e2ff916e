# The environment every rule runs in with `snakemake --sdm conda`: the package's dependencies
# (pyproject.toml) from conda-forge, then the package itself from this checkout.
# `-e ../..` is resolved by conda relative to the env file it installs from: Snakemake copies this
# file to .snakemake/conda/<hash>.yaml, and ../.. from there is the working directory, i.e. the
# checkout when snakemake runs from its top (the default; keep the default --conda-prefix).
channels:
  - conda-forge
  - nodefaults
dependencies:
  - python >=3.11
  - numpy >=1.26
  - scipy >=1.11
  - xarray >=2024.1
  - netcdf4 >=1.6.5
  - pandas >=2.1
  - pyyaml >=6.0
  - jsonschema >=4.18
  - matplotlib-base >=3.8
  - seaborn-base >=0.13
  - statsmodels >=0.14
  - imageio >=2.31
  - imageio-ffmpeg >=0.4.9
  - optuna >=5.0
  - salib >=1.5
  - scikit-learn >=1.3
  - pip
  - pip:
      - -e ../..
