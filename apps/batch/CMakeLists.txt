# copvk_batch: which bundles one task of a batch runs (docs/batch.md): the bundle list, its
# names, and the shard taken from --shard, a Slurm job array or a Kubernetes Indexed Job.
copvk_app_library(batch SOURCES bundle_list.cpp shard.cpp PUBLIC copvk::engine)
