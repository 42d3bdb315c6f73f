# An image with handloop installed and the scenario library beside it, for the batch
# examples (ci/examples/kubernetes_*.yaml). Build from the repository root:
#   docker build -f ci/examples/Dockerfile -t registry.example.com/handloop:COMMIT .
FROM debian:12
COPY . /src
RUN bash /src/ci/setup.sh && bash /src/ci/build.sh \
 && cmake --install /src/build --prefix /usr/local \
 && mkdir -p /opt/handloop && cp -r /src/scenarios /opt/handloop/scenarios \
 && rm -rf /src/build
WORKDIR /opt/handloop
