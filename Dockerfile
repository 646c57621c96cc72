# shader-grader in a container: the same system packages as `make setup`, entrypoint the CLI.
#   docker build -t shader-grader .
#   docker run --rm -v "$PWD:/work" -w /work shader-grader check my_shader.frag
FROM python:3.11-slim-bookworm

RUN apt-get update \
 && apt-get install -y --no-install-recommends \
      libegl1 libgl1 libegl-mesa0 libgl1-mesa-dri glslang-tools spirv-tools spirv-cross \
 && rm -rf /var/lib/apt/lists/*

WORKDIR /opt/shader-grader
COPY pyproject.toml README.md ./
COPY grader ./grader
RUN pip install --no-cache-dir . \
 && shader-grader --version

ENV MESA_SHADER_CACHE_DIR=/tmp/mesa-cache
ENTRYPOINT ["shader-grader"]
