#version 330 core
in float depth;
out float stored;

void main() {
    stored = depth;
}
