// Shading of the input surface: plain grey, or the harmonic field u as a
// colour map with isolines, both computed per pixel from per-vertex u (u is
// linear on each triangle, as the pipeline treats it, so isolines drawn this
// way are the ones `hquad` traces, not a texture's approximation).
import * as THREE from 'three';

// The colour map, low to high: a blue-to-red ramp through teal and sand, light
// enough in the middle that dark isolines stay readable everywhere. The legend
// draws the same stops (colormapCss) so the two cannot drift apart.
export const COLORMAP = [
  [0.0, [0.19, 0.28, 0.73]],
  [0.25, [0.2, 0.6, 0.86]],
  [0.5, [0.55, 0.82, 0.62]],
  [0.75, [0.98, 0.76, 0.35]],
  [1.0, [0.8, 0.2, 0.16]],
];

export function colormapCss() {
  const stops = COLORMAP.map(([t, c]) => `rgb(${c.map((x) => Math.round(x * 255)).join(',')}) ${t * 100}%`);
  return `linear-gradient(to top, ${stops.join(', ')})`;
}

/** The colour of field value t in [0, 1] as [r, g, b] in [0, 1]. */
export function colormap(t) {
  t = Math.min(1, Math.max(0, t));
  for (let i = 1; i < COLORMAP.length; ++i) {
    const [t1, c1] = COLORMAP[i];
    if (t <= t1) {
      const [t0, c0] = COLORMAP[i - 1];
      const s = (t - t0) / (t1 - t0);
      return c0.map((x, k) => x + s * (c1[k] - x));
    }
  }
  return COLORMAP[COLORMAP.length - 1][1];
}

const vertexShader = /* glsl */ `
attribute float u;
varying float vU;
varying vec3 vViewPos;
varying vec3 vNormal;
void main() {
  vU = u;
  vec4 mv = modelViewMatrix * vec4(position, 1.0);
  vViewPos = mv.xyz;
  vNormal = normalMatrix * normal;
  gl_Position = projectionMatrix * mv;
}`;

const glslColormap = () => {
  let code = 'vec3 colormap(float t) {\n  t = clamp(t, 0.0, 1.0);\n';
  for (let i = 1; i < COLORMAP.length; ++i) {
    const [t0, c0] = COLORMAP[i - 1];
    const [t1, c1] = COLORMAP[i];
    const v = (c) => `vec3(${c.map((x) => x.toFixed(4)).join(', ')})`;
    code += `  if (t <= ${t1.toFixed(4)}) return mix(${v(c0)}, ${v(c1)}, (t - ${t0.toFixed(4)}) / ${(t1 - t0).toFixed(4)});\n`;
  }
  return code + `  return vec3(1.0);\n}\n`;
};

const fragmentShader = /* glsl */ `
uniform float showField;
uniform float isolines;
uniform vec3 baseColor;
varying float vU;
varying vec3 vViewPos;
varying vec3 vNormal;
${glslColormap()}
void main() {
  // Two-sided head-light shading; the flat (face) normal where the vertex
  // normals disagree with it keeps sharp creases readable.
  vec3 faceN = normalize(cross(dFdx(vViewPos), dFdy(vViewPos)));
  vec3 n = normalize(vNormal);
  if (dot(n, faceN) < 0.5) n = faceN;
  vec3 toEye = normalize(-vViewPos);
  float diffuse = abs(dot(n, toEye));
  vec3 albedo = showField > 0.5 ? colormap(vU) : baseColor;
  // Back faces (the inside of an open mesh) are drawn darker, as Blender does.
  if (!gl_FrontFacing) albedo *= 0.55;
  vec3 color = albedo * (0.35 + 0.65 * diffuse);
  float spec = pow(max(dot(reflect(-toEye, n), toEye), 0.0), 40.0);
  color += 0.12 * spec;
  if (showField > 0.5 && isolines > 0.5) {
    // Distance to the nearest level k / isolines, in pixels (fwidth): lines
    // one pixel wide at any zoom, anti-aliased.
    float s = vU * isolines;
    float w = fwidth(s);
    float d = abs(fract(s + 0.5) - 0.5) / max(w, 1e-6);
    // A plateau (a constraint curve's triangles, all at one value) has no
    // gradient: a level equal to its value would paint it solid, so lines
    // are drawn only where u changes; the plateau's border still shows one.
    // Levels 0 and 1 are the extremes themselves (the constrained minima and
    // maxima), not isolines: drawn, they smear over the triangles around a
    // constrained loop.
    float level = floor(s + 0.5);
    bool inner = level > 0.5 && level < isolines - 0.5;
    float line = (w < 1e-5 || !inner) ? 0.0 : 1.0 - smoothstep(0.5, 1.5, d);
    color = mix(color, vec3(0.08), 0.8 * line);
  }
  gl_FragColor = vec4(color, 1.0);
}`;

export function makeFieldMaterial() {
  return new THREE.ShaderMaterial({
    vertexShader,
    fragmentShader,
    side: THREE.DoubleSide,
    uniforms: {
      showField: { value: 0 },
      isolines: { value: 20 },
      baseColor: { value: new THREE.Color(0.72, 0.72, 0.7) },
    },
    // The wireframe and the markers sit on the surface: push the surface back
    // a little so they win the depth test instead of flickering.
    polygonOffset: true,
    polygonOffsetFactor: 1,
    polygonOffsetUnits: 1,
  });
}
