import '../src/widget/index';

const count = Number(new URLSearchParams(location.search).get('n') ?? 20);
const grid = document.getElementById('grid');
if (!grid) throw new Error('widgets.html has no #grid');
for (let i = 0; i < count; i++) {
  const body = document.createElement('atlas-body');
  body.setAttribute('controls', '');
  body.setAttribute('camera-orbit', `${((i * 37) % 360) - 180}deg 80deg`);
  // Each widget its own body: the first skeleton component and one expression vary along the grid.
  body.setAttribute('params', JSON.stringify({ skeleton: { coefficients: [((i % 5) - 2) * 0.8] }, expression: [] }));
  grid.append(body);
}
