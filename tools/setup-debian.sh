#!/usr/bin/env bash
# Installs the Debian 12 packages ashlar builds and runs with (skips what is already there):
# the Vulkan loader and headers, lavapipe (Mesa's CPU Vulkan driver), the Khronos validation
# layers, shaderc/glslang/SPIRV-Tools (linked statically by renderer/glslang-link) and vulkaninfo;
# for `ashlar view` and its tests the X server Xvfb and the X libraries winit opens at run time
# (Xlib, Xlib-xcb, Xcursor, XInput2, Xrandr, xkbcommon-x11), and weston, whose headless backend
# is the Wayland compositor of the Wayland tests, and xdotool, which types and drags in them.
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive
need=(mesa-vulkan-drivers libvulkan1 libvulkan-dev vulkan-validationlayers libshaderc-dev glslang-dev spirv-tools vulkan-tools xvfb xauth libx11-xcb1 libxcursor1 libxi6 libxrandr2 libxkbcommon-x11-0 weston xdotool)
missing=()
for p in "${need[@]}"; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
