/**
 * The texture coordinates of MediaPipe's canonical face mesh, one (u, v) per vertex for the 468 mesh
 * vertices, from canonical_face_model.obj of google-ai-edge/mediapipe @85c0cdc7
 * (mediapipe/modules/face_geometry/data/, Apache-2.0): its `vt` lines, mapped to vertices through its
 * `f v/vt` pairs (every vertex has one texture coordinate), v up (OpenGL: v = 0 is the image's bottom row,
 * as three's textures load with flipY). The layout is canonical_face_model_uv_visualization.png's. Stored
 * as u, v x 65535 rounded, uint16 little-endian, base64 (a 1/65535 step: exact at any texture size).
 */
export const FACE_UV_B64 =
  '/n/zWAGA13P+f8tla3sshwmADHn6f3KA4H9TmSpKhp79fwaw/3/mugGAl+QBgHFVAYAeUgGAwk7+fwJO/n9IS/5/1kf+f1JD/X/4N/N/4G9JeRRt' +
  '2xrwvq1dJZe5VkOWpU8tl1BGYZyzZKaYYVjup75eZ6e/URmnQ0x6pW8/1ZaaZUEotEfYnzcbnJm9NdCbFlsxd8R4f1lied9RlXC/VyRqXVVLc7NR' +
  'xG07Uf5frkWZfM5zPHz8eP1Bfa+2ZnmLCG6Oc91rXHfiRst3vnsbgFNWlLfgS+20VythzpRyh7JzZGelwFqfTTsRGEVXcVttBHVLaslhJ05zZEhO' +
  '7kZiuixs0G/LYvi3E2KBvthUWuHcOpvEUF2Vz8g6UbNcLKO4Dnl0VWNy21Q6bHxT/3GAa1pjWE4tZyBLVGdZTsV1X3FgbsFOwnPBTrJ5wU5Ad4c4' +
  '6niGQxx5OkgeeZ1LGHkCTo1tAk4tbeVLVGzESRZrqkfdY0VckgOhcPp/e2vHafpN3WhVTNR3AWY4bPxpjHb9Z0NfzoamVQGBY2n6c/89MdpwSm3M' +
  'zFNUvkZmRkAVcQK9BW7pz4VpHuT5Sd6ZDDiIkKxp3ZnTQQGlfG3hj8Zyi3a2Ld2KTz/1iklJRog0VQ6KZl6DjSJmPZH2eR2YcjDgeZ06qqagfQZw' +
  'mGfOg/wEM5kebV6UoWWCczdEfp9qcCV7RggLW0dr45x4dod+LT1iOL4yBiuIG5F1AS9+Qmkik6rBYuodsH2ta+Rhzn2lLDKanFGQmuZXcplmZS9K' +
  'GTBVaVVuUg6pUQoaKURbIQGANs/+f6kLvV3mmalkvZoOaeKb6zFrqH9jQaOvXd6k5lcHpZxRQ6QpTQij4g5QrilN0Jz/f65hdGo0YBhyFW9Bdx1h' +
  '+n8CpulJGC7VVa0lxXD7GNggQzWlaEigonRWjPd/TBccYGgTPR2OYttyAk6xcp1LdXLBSOBx6kQVbrI7I2h3UJZmpVF0ZIJSK14JVng/D2boc0OU' +
  't2/eo4lqm6HTacFOXzoBUeB3t6VPaRcy/3+5h6l6ro7+f3OPnm6kgfh/EiL6f6Mt4HRJLjRYK0EAYQ1t0V9GONdR5G1uW05ll0vgYJ9yNSM2acR9' +
  'X1CFOaha/C8VU8dLaDCMWp9HDElCIjpRNlbyWgxukYiddI1z5m/scKB3Vngqai6qhmBerRdYCq4YUHutlUizqsI9AZ5dGv+HgkRPk0JMG5FcVe2Q' +
  'zl3pkmFlU5WNa/uW8AHrhNVuNG5pdVqFNXlKdOB5qG/td+dxGm/qasd74G+EexJsK202nGJwf5o3c32ZKkq6odRG+aKShC6H1bWGnraGFG0k5fC+' +
  'UqIll0apQ5ZasC2Xr7lhnEubppiep+6nQaFnp0CuGae8s3qlkMDVlliaOihLuNifyOScmULK0JvcpCt3O4d/WZ6G31Fqj79X25VdVbSMs1E7kjtR' +
  '9p+bRVeD5XPdgwZ5A758rz+ZhosBkpBzIZRkdxy5y3c1hBeAramStyC067So1GHOaY2KsoybZ6U6paRNxO4YRaiOW237iktqNp4nToqbSE4SuWC6' +
  '0ZPUbzSd9rftnX6+I6tM4STFmsSyoo3POMVQs6PTo7jxhnRVnI3bVMWTfFMAjoBrpZxYTtKYIEurmFlOOopfcZ+RwU49jMFOTYbBTrqIijgVh4ZD' +
  '44Y6SOGGnUvnhgJOcpICTtKS5Uurk8RJ6ZSqRyWcLlxt/KFwOJb6TSKXVUwriAFmx5MAanOJ/WemoNKGY6oJgZ6WAHQAwjHakbVpzDSsUL60mUFA' +
  '6o4Cvf+R58+RlhXkBrbemfPHiZBVlt+ZLL4BpXiS9Y9HjaN2SdLdirDA9oq4tkmIx6oRio+hh43RmUmRAoYomIzP4HlixaqmVoLxb2WY1YMD+zOZ' +
  '0JJ6lF2aiXPIu36fhI8he7n3C1u7lOKcqImffs7CYjhBzQYrduSQdfzQfkKX3ZOqM53jHUqCqmsxnt99WtMxmmOukJoZqHKZmZovSuTPVWlpkTEO' +
  'Vq4KGta7WyFCouaZVpu9mvOW45sVzmuogJxBo1Ci3qQZqAelY65DpNayCKMd8VCu1rLQnIyVOmDnjRVvvogdYRK2Fi4lqqolIY/tGCffQzVbl0ig' +
  'WYtkjOOfaBPB4o1iJI0CTk6NnUuKjcFIH47qROeRozvcl3dQaZmlUYubglLGoSVWhMAQZhaMYJREkOKjdpWboSyWwU6bxQFRFojDpZ+WEDJShbSO' +
  'Z5GrgRSLRS7CpyZB+p4NbSSgPTghruVtjKRKZWS042BQjS0jzZbJfZmvgjlOpfcv46zIS5TPi1pZuAtJu906Ucap+1rwkZ6IaIudcxCQ83AwiEh4' +
  '1JUxqnmfXq3opwmu5696rWu3s6o9wgGeouX+h327UJO9sxyRoarukC2i65KXmlqVZJQNlxD+64QzkTpulopmhcyGMXQfhqhvEojnceeQ7GoshNtv' +
  'eYQQbNeSNZyJj8uavIypmdW1uqErufmi';
