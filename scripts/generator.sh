#!/usr/bin/env bash
# Prints the CMake generator option for a build folder: "-G Ninja" for a new folder when ninja is installed, nothing
# for a folder already configured (CMake refuses to change the generator of a folder) or without ninja (Make).
#   cmake -S . -B DIR $(scripts/generator.sh DIR) ...
if [ ! -f "${1:?build folder}/CMakeCache.txt" ] && command -v ninja > /dev/null; then echo "-G Ninja"; fi
