name: "broken"
arms: [ {name: right
