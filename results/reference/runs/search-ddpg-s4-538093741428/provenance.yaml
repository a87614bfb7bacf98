crate_version: 0.1.0
git_commit: 1814c80
rustc: rustc 1.95.0 (59807616e 2026-04-14)
cpu_model: Intel(R) Xeon(R) Processor
cpu_features:
- sse
- sse2
- avx
- fma
- avx512f
kernel: fma
threads: 1
wall_seconds: 156.13188321
command:
- ../bin/repro-1814c80
- run
- manifests/table6.yaml
- manifests/table7.yaml
- manifests/table5.yaml
- manifests/fig8.yaml
- manifests/table4.yaml
- manifests/table3.yaml
- manifests/fig7.yaml
- --profile
- reference
- --results
- .
- --jobs
- '2'
- --yes
