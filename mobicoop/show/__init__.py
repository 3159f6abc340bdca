"""Pictures of runs: figures, the offline HTML animation and the live meshcat viewer."""
