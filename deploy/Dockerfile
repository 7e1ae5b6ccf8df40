# pemrender serve in a container: docker build -f deploy/Dockerfile -t pemrender .
# Builds offline from Debian packages alone (apt is the only download). Not built by the
# tests (no container daemon there); tests/deploy/test_runtime_packages.py checks the
# runtime package list against the binary instead.

FROM debian:bookworm-slim AS build
WORKDIR /src
# The install script first, so the package layer is cached across source changes.
COPY scripts/install-deps.sh scripts/
RUN scripts/install-deps.sh && rm -rf /var/lib/apt/lists/*
COPY . .
RUN rm -rf build && cmake --preset release -B build >/dev/null \
 && cmake --build build -j "$(nproc)" --target pemrender \
 && strip --strip-debug -o /pemrender build/cli/pemrender

FROM debian:bookworm-slim
# One list (comments and blank lines skipped) shared with the test that checks it.
COPY deploy/runtime-packages.txt /tmp/
RUN apt-get update -q \
 && DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
      $(sed -e 's/#.*//' /tmp/runtime-packages.txt) \
 && rm -rf /var/lib/apt/lists/* /tmp/runtime-packages.txt
COPY --from=build /pemrender /usr/bin/pemrender
# A fixed uid, so Kubernetes' runAsNonRoot and volume ownership can name it.
RUN useradd --system --uid 10001 --home-dir /nonexistent --shell /usr/sbin/nologin pemrender \
 && mkdir -p /var/cache/pemrender && chown pemrender: /var/cache/pemrender
VOLUME /var/cache/pemrender
USER 10001
ENV PEMRENDER_LISTEN=0.0.0.0:8080 \
    PEMRENDER_CACHE_DIR=/var/cache/pemrender
EXPOSE 8080
# bash's /dev/tcp: no curl in the image for one probe.
HEALTHCHECK --interval=15s --timeout=3s --start-period=20s --retries=3 \
  CMD ["bash", "-c", "exec 3<>/dev/tcp/127.0.0.1/8080 && printf 'GET /healthz HTTP/1.0\\r\\n\\r\\n' >&3 && head -n1 <&3 | grep -q ' 200 '"]
# SIGTERM (docker stop) drains the renders in flight; give it longer than the deadline:
# docker stop -t 90.
STOPSIGNAL SIGTERM
ENTRYPOINT ["/usr/bin/pemrender", "serve"]
CMD ["--listen", "0.0.0.0:8080", "--cache-dir", "/var/cache/pemrender"]
