// What a path does where it meets an SDF object, or where it leaves the glass it was
// crossing: mirrors reflect; glass reflects or refracts, picked by Fresnel with one
// branch per sample so that the progressive average converges to the Fresnel-weighted
// sum; anything else ends the path, at a surface to shade or with a known radiance.
// A refraction takes two calls, in and out of the glass, so that the normal is computed
// at one call site (GLSL inlines every call, and each copy of the scene's distance
// costs time in every pixel). Scenes without objects use sdf/no_objects.glsl instead.

// A per-pixel, per-sample uniform number in [0, 1) (Hoskins' hash without sine).
float hash13(vec3 p) {
  p = fract(p * 0.1031);
  p += dot(p, p.zyx + 31.32);
  return fract((p.x + p.y) * p.z);
}

// object: the hit (or, when exiting, the exit from the glass group insideGroup).
// Returns kPathContinues, kPathOpaque (surface and tSegment set) or kPathSegment
// (segment and tSegment set); the outputs it does not name are undefined.
int objectInteraction(SdfHit object, bool exiting, int iteration, vec3 rdDx, vec3 rdDy,
                      inout vec3 ro, inout vec3 rd, inout vec3 radiance, inout vec3 throughput,
                      inout int bounce, inout int insideGroup, inout int insideMaterial,
                      out Surface surface, out vec3 segment, out float tSegment) {
  vec3 p = ro + rd * object.t;
  vec3 n = sdfNormal(p, object.t, object.group);
  float bias = 2e-3 + 2e-5 * length(p);
  float ior = materialAlbedo[object.material].w;
  if (exiting) {
    // Out of the glass (total internal reflection leaves along the reflected
    // direction, to be traced inside again).
    vec3 outDir = refract(rd, -n, ior);
    if (dot(outDir, outDir) < 1e-8) {
      ro = p - n * bias;
      rd = reflect(rd, -n);
      ++bounce;
      return kPathContinues;
    }
    ro = p + n * bias;
    rd = normalize(outDir);
    insideGroup = -1;
    ++bounce;
    return kPathContinues;
  }
  int type = materialIds[object.material].x;
  if ((type == kMaterialMirror || type == kMaterialGlass) && bounce < march.w) {
    // Fog over the segment so far, then continue along the new direction.
    Media media = mediaAlong(ro, rd, object.t, true);
    radiance += throughput * media.inscattered;
    throughput *= media.transmittance * materialAlbedo[object.material].rgb;
    float f0 = (ior - 1.0) * (ior - 1.0) / ((ior + 1.0) * (ior + 1.0));
    float fresnel = schlickFresnel(f0, -dot(rd, n));
    if (type == kMaterialMirror || hash13(vec3(imagePixelCentre(), float(march.y * 8 + bounce))) < fresnel) {
      ro = p + n * bias;
      rd = reflect(rd, n);
      ++bounce;
      return kPathContinues;
    }
    // Into the glass. The march stops up to its tolerance outside the surface:
    // start the inside trace that far plus the bias below it.
    rd = refract(rd, n, 1.0 / ior);
    ro = p - n * (sdfHitTolerance(object.t) + bias);
    insideGroup = object.group;
    insideMaterial = object.material;
    return kPathContinues;
  }
  tSegment = object.t;
  if (type == kMaterialEmissive || type == kMaterialMirror || type == kMaterialGlass) {
    // Emissive, or a mirror or glass at the last bounce: what they would reflect.
    segment = type == kMaterialEmissive ? materialEmission[object.material].rgb
                                        : skyRadiance(reflect(rd, n)) * materialAlbedo[object.material].rgb;
    return kPathSegment;
  }
  surface = objectSurface(p, n, object.material, object.group,
                          iteration == 0 ? hitFootprint(rd, object.t, n, rdDx, rdDy) : Footprint(vec3(0.0), vec3(0.0)));
  return kPathOpaque;
}

// The primary hit's surface for the AOVs (HAS_AOV): its normal and its material's albedo
// (a metal's F0, a glass's tint).
void objectAov(SdfHit object, vec3 ro, vec3 rd, out vec3 n, out vec3 albedo) {
  n = sdfNormal(ro + rd * object.t, object.t, object.group);
  albedo = materialAlbedo[object.material].rgb;
}
