# One command sets up and runs the study (`make reproduce`), one sets up and runs the tests (`make test`).
# Both work as root on a fresh Debian 12: they install YADE with apt when it is missing and create .venv.
SHELL := /bin/bash
PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
JOBS ?= 2
CONFIG ?= config/config.yaml
# PROFILE=quick runs the same study at another fidelity profile (one switch, no config edit)
PROFILE ?=
SMK_CONFIG := --configfile $(CONFIG) $(if $(PROFILE),--config profile=$(PROFILE))

.PHONY: setup yade venv test test-fast reproduce reanalysis report clean slurm-check

setup: yade venv

# YADE must come from Debian's package (2023.02a); it runs in Debian's /usr/bin/python3, never in the venv.
yade:
	@if ! dpkg -s yade >/dev/null 2>&1; then \
	  echo "installing YADE from Debian (apt-get install -y yade)"; \
	  apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq yade; \
	fi

$(BIN)/demcal: pyproject.toml
	@$(PYTHON) -m venv --help >/dev/null 2>&1 && $(PYTHON) -c 'import ensurepip' 2>/dev/null || \
	  (apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq python3-venv python3-pip)
	$(PYTHON) -m venv $(VENV)
	$(BIN)/pip install -q --upgrade pip
	$(BIN)/pip install -q -e '.[test]'
	@touch $@

venv: $(BIN)/demcal

# two pytest workers, one test file each (module-scoped fixtures stay in one worker): the
# single-core YADE tests then share the 2 cores instead of queueing behind each other; files in
# collection order (--no-loadscope-reorder), which tests/conftest.py starts with the longest
test: setup
	$(BIN)/python -m pytest -q -rs -n $(JOBS) --dist loadfile --no-loadscope-reorder --durations=15 tests

# statistics only: no YADE needed
test-fast: venv
	$(BIN)/python -m pytest -q -m "not yade" tests

reproduce: setup
	$(BIN)/snakemake -j$(JOBS) $(SMK_CONFIG)
	$(BIN)/snakemake $(SMK_CONFIG) --report results/report.html

reanalysis: venv
	$(BIN)/snakemake -j$(JOBS) --configfile $(CONFIG) reanalysis

# The SLURM proof (root; installs slurm-wlm + munge from Debian): the tiny study locally, then the
# same study through profiles/slurm on a localhost SLURM, every result compared with the local one.
slurm-check: setup
	$(BIN)/snakemake -j$(JOBS) --configfile config/tiny.yaml
	profiles/slurm/local_slurm.sh config/tiny.yaml

clean:
	rm -rf results .snakemake
