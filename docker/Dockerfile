# syntax=docker/dockerfile:1
# tpps render service image: headless, Mesa's software EGL (llvmpipe) so it runs without a GPU.
# Build from the repository root (the context must be the root):
#   docker build -f docker/Dockerfile -t tpps .
#   docker run --rm -p 8080:8080 tpps                       # -> tpps serve on :8080
#   docker run --rm -v $PWD/scenes:/in -v $PWD/out:/out tpps batch /in -o /out
# See README.md ("Running at scale") for replicas (docker/compose.yaml) and Kubernetes (docker/k8s/).
#
# NVIDIA GPUs (NVIDIA Container Toolkit): run with `--gpus all` (compose: deploy.resources
# .reservations.devices; k8s: nvidia.com/gpu limits). The toolkit mounts libEGL_nvidia.so.0
# only when NVIDIA_DRIVER_CAPABILITIES includes "graphics" (set below); GLVND finds it through
# the vendor file /usr/share/glvnd/egl_vendor.d/10_nvidia.json written below. Where no NVIDIA
# library is mounted GLVND skips that vendor and uses Mesa's (50_mesa.json), so one image
# serves both. `tpps info` shows the backend picked; TPPS_EGL_DEVICE selects a device by index.

############################ build ############################
FROM debian:bookworm AS build
ENV DEBIAN_FRONTEND=noninteractive
WORKDIR /src
# The single package list: the same script and file `make run` / `make test` use.
COPY scripts/install-deps.sh scripts/packages.txt scripts/
RUN ./scripts/install-deps.sh && rm -rf /var/lib/apt/lists/*
# Sources only (no host build trees; see also Dockerfile.dockerignore).
COPY CMakeLists.txt ./
COPY cmake/ cmake/
COPY renderer/ renderer/
COPY shaders/ shaders/
COPY server/ server/
COPY cli/ cli/
COPY tests/ tests/
COPY bench/ bench/
COPY examples/ examples/
COPY docker/runtime-packages.sh docker/
RUN cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release \
 && cmake --build build --target tpps \
 && strip build/tpps \
 && build/tpps --version
# The runtime list is derived from what was just built: the owners of every library ldd
# resolves, plus the GL libraries loaded with dlopen (docker/runtime-packages.sh).
RUN docker/runtime-packages.sh build/tpps > /runtime-packages.txt && cat /runtime-packages.txt

############################ runtime ############################
FROM debian:bookworm-slim AS runtime
ENV DEBIAN_FRONTEND=noninteractive
COPY --from=build /runtime-packages.txt /tmp/runtime-packages.txt
RUN apt-get update \
 && xargs -a /tmp/runtime-packages.txt apt-get install -y --no-install-recommends \
 && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages.txt
# GLVND vendor file for the NVIDIA EGL driver (used only where the toolkit mounts it).
RUN mkdir -p /usr/share/glvnd/egl_vendor.d \
 && printf '{"file_format_version": "1.0.0", "ICD": {"library_path": "libEGL_nvidia.so.0"}}\n' \
      > /usr/share/glvnd/egl_vendor.d/10_nvidia.json
ENV NVIDIA_DRIVER_CAPABILITIES=graphics,compute,utility
COPY --from=build /src/build/tpps /usr/local/bin/tpps
COPY --from=build /src/examples /opt/tpps/examples
RUN useradd --system --uid 10001 --home-dir /nonexistent --shell /usr/sbin/nologin tpps \
 && tpps --version
USER 10001
EXPOSE 8080
# llvmpipe starts one rasterizer thread per CPU it sees; in a CPU-limited container set
# LP_NUM_THREADS to the CPU limit (compose.yaml and k8s/deployment.yaml do).
ENTRYPOINT ["tpps"]
CMD ["serve", "--host", "0.0.0.0", "--port", "8080"]
