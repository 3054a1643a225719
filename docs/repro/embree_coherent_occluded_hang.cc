// Minimal reproducer of the Embree 3.13.5 hang of docs/simulator.md (Speed): rtcOccluded16 in a
// coherent intersect context (RTC_INTERSECT_CONTEXT_FLAG_COHERENT) never returns for a packet of
// one valid ray into a scene that holds one triangle through an instance, when the stack it runs
// on holds non-zero bytes (what an earlier call, such as an incoherent rtcOccluded16, leaves
// there): Embree reads stack memory it did not write. A zeroed stack, the mesh without the
// instance, or rtcIntersect16 instead of rtcOccluded16 return. Not part of the build:
//   g++ -O2 -std=c++17 docs/repro/embree_coherent_occluded_hang.cc -o hang -lembree3
//   printf '3 1\n1 1 1\n1.5 1 1\n1 1.5 1\n0 1 2\n1 0 0 0 1 0 0 0 1 0 0 0\n' > tri.txt
//   ./hang tri.txt 0 1 255     # coherent rtcOccluded16, stack filled with 0xff: Alarm clock (3 s)
//   ./hang tri.txt 0 1 0       # the same on a zeroed stack: returns
//   ./hang tri.txt 0 2 255     # the triangle without the instance: returns
//   ./hang tri.txt 0 1 255 i   # rtcIntersect16: returns
//   ./hang tri.txt 0 0         # an incoherent call first, no scrubbing: hangs
// Arguments: MESH (vertex and face counts, vertices, faces, a column-major 3x4 instance
// transform; floats as printf %a or decimal) [scene flags: 0 none, 1 robust] [mode: 0 incoherent
// then coherent, 1 coherent only, 2 no instance (the mesh in world space), 3 coherent twice]
// [stack byte before the coherent call, -1: none] [i: rtcIntersect16].
#include <embree3/rtcore.h>
#include <unistd.h>
#include <cstdio>
#include <cstdlib>
#include <vector>

// Overwrites the stack below the caller's frame with `byte`.
__attribute__((noinline)) void ScrubStack(int byte) {
  volatile unsigned char pad[256 * 1024];
  for (unsigned i = 0; i < sizeof pad; ++i) pad[i] = static_cast<unsigned char>(byte);
}

int main(int argc, char** argv) {
  setvbuf(stdout, nullptr, _IONBF, 0);
  const int scrub = argc > 4 ? std::atoi(argv[4]) : -1;
  const bool intersect = argc > 5 && argv[5][0] == 'i';  // rtcIntersect16 instead
  FILE* in = std::fopen(argv[1], "r");
  const unsigned flags = argc > 2 ? std::atoi(argv[2]) : 0;
  const int mode = argc > 3 ? std::atoi(argv[3]) : 0;
  size_t nv = 0, nf = 0;
  if (std::fscanf(in, "%zu %zu", &nv, &nf) != 2) return 2;
  std::vector<float> v(3 * nv);
  std::vector<unsigned> f(3 * nf);
  for (auto& x : v)
    if (std::fscanf(in, "%a", &x) != 1) return 2;
  for (auto& x : f)
    if (std::fscanf(in, "%u", &x) != 1) return 2;
  float xfm[12];
  for (auto& x : xfm)
    if (std::fscanf(in, "%a", &x) != 1) return 2;
  RTCDevice device = rtcNewDevice("threads=1");
  auto mesh_scene = [&](bool world) {
    RTCScene s = rtcNewScene(device);
    rtcSetSceneFlags(s, static_cast<RTCSceneFlags>(flags));
    rtcSetSceneBuildQuality(s, RTC_BUILD_QUALITY_HIGH);
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vb = static_cast<float*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12, nv));
    for (size_t i = 0; i < nv; ++i) {
      const float* p = &v[3 * i];
      for (int r = 0; r < 3; ++r)
        vb[3 * i + r] =
            world ? xfm[r] * p[0] + xfm[3 + r] * p[1] + xfm[6 + r] * p[2] + xfm[9 + r] : p[r];
    }
    auto* ib = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, nf));
    for (size_t i = 0; i < 3 * nf; ++i) ib[i] = f[i];
    rtcCommitGeometry(g);
    rtcAttachGeometry(s, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(s);
    return s;
  };
  RTCScene scene;
  if (mode == 2) {
    scene = mesh_scene(true);
  } else {
    RTCScene inner = mesh_scene(false);
    scene = rtcNewScene(device);
    rtcSetSceneFlags(scene, static_cast<RTCSceneFlags>(flags));
    RTCGeometry ig = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(ig, inner);
    rtcSetGeometryTransform(ig, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, xfm);
    rtcCommitGeometry(ig);
    rtcAttachGeometry(scene, ig);
    rtcReleaseGeometry(ig);
    rtcCommitScene(scene);
  }
  for (int call = (mode == 1 ? 1 : 0); call < 2; ++call) {
    const bool coherent = call == 1 || mode == 3;
    alignas(64) RTCRay16 ray{};
    alignas(64) int valid[16] = {};
    valid[15] = -1;
    for (int i = 0; i < 16; ++i) {
      ray.dir_z[i] = 1.0f;
      ray.mask[i] = ~0u;
      ray.id[i] = i;
    }
    ray.org_x[15] = 0x1.38e5c2p-2f;
    ray.org_y[15] = 0x1.9581eap-2f;
    ray.org_z[15] = 0x1.4f8b58p-17f;
    ray.dir_x[15] = 0x1.c5040ep-4f;
    ray.dir_y[15] = -0x1.04f30cp-1f;
    ray.dir_z[15] = 0x1.b4db08p-1f;
    ray.tfar[15] = 0x1.c20d78p+0f;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    if (coherent) context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
    if (scrub >= 0 && call == 1) ScrubStack(scrub);
    alarm(3);
    if (intersect) {
      alignas(64) RTCRayHit16 rh{};
      rh.ray = ray;
      for (int i = 0; i < 16; ++i) rh.hit.geomID[i] = rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect16(valid, scene, &context, &rh);
      ray = rh.ray;
    } else {
      rtcOccluded16(valid, scene, &context, &ray);
    }
    alarm(0);
    std::printf("call %d coherent %d: tfar %a\n", call, coherent, ray.tfar[15]);
  }
  return 0;
}
