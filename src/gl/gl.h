// The one include for GL declarations (glad2, GL 4.5 core). Only code under src/gl and
// src/render/renderer.* includes this, so everything else builds without GL.
#pragma once

#include <glad/gl.h>
