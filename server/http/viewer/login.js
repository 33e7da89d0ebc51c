// The viewer's key page (login.html): the key into a cookie for this server, then back
// to the viewer, which the server opens once the cookie carries the key.
'use strict';
if (document.cookie.split('; ').some((c) => c.startsWith('quadgrasp_api_key=')))
  document.getElementById('refused').hidden = false;
document.getElementById('login').addEventListener('submit', (e) => {
  e.preventDefault();
  const key = document.getElementById('key').value.trim();
  document.cookie = 'quadgrasp_api_key=' + encodeURIComponent(key) + '; path=/; SameSite=Strict';
  location.href = '/viewer' + location.search;
});
