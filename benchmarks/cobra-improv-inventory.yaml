# The module set of benchmarks/cobra_search_bench.py (issue #26): the IMPROV database
# (TUM; from timor-python, MIT licence: examples/modules/LICENSE-timor), every module
# type, each up to 10 times, as Timor's GA searches it (12 genes: the base, up to 10
# modules, an end-effector link; any module in any slot where the connectors fit).
name: improv-cobra-bench
units: {length: mm}
catalogs: [../examples/modules/improv/modules.json]
count: 10                    # every module type of the database, up to 10 times
base: base                   # the base plate first
dof: {min: 0, max: 20}       # 10 PowerBalls at most (2 joints each)
module_count: {min: 2, max: 12}
