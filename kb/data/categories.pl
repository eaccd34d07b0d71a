/*  Object categories for FOON compression (FOON-GEN, section 6.3 of the
    dissertation).  Facts only; the rules are in kb/generalize/category.pl.

    object_category(Label, Category): Label belongs to Category, its most
    specific category.  Each label has at most one category.
    category_parent(Child, Parent): Child is a narrower category of Parent.

    Categories are named in terms of use in cooking, as the dissertation's
    list of 57 is (spices, open containers, condiments, vegetables with
    leafy and root vegetables, cutlery, eating utensils, ...).  Every label
    of kb/examples/ and of the FOON-111 sample corpus has a category; the
    few more labels (spinach, ketchup, corn starch, muffin pan, ...) are
    common kitchen items that users' kitchens name.  Annotators' typos keep
    the category of the word they meant ('bow', 'choocolate').
*/

%   category_parent(Child, Parent)
category_parent('produce', 'foods').
category_parent('vegetables', 'produce').
category_parent('leafy vegetables', 'vegetables').
category_parent('root vegetables', 'vegetables').
category_parent('allium vegetables', 'vegetables').
category_parent('fruit vegetables', 'vegetables').
category_parent('legumes', 'vegetables').
category_parent('fruits', 'produce').
category_parent('citrus fruits', 'fruits').
category_parent('berries', 'fruits').
category_parent('melons', 'fruits').
category_parent('seasonings', 'foods').
category_parent('spices', 'seasonings').
category_parent('herbs', 'seasonings').
category_parent('condiments', 'foods').
category_parent('sauces', 'foods').
category_parent('sweeteners', 'foods').
category_parent('oils', 'foods').
category_parent('proteins', 'foods').
category_parent('meats', 'proteins').
category_parent('poultry', 'meats').
category_parent('pork', 'meats').
category_parent('beef', 'meats').
category_parent('seafood', 'proteins').
category_parent('eggs', 'proteins').
category_parent('soy foods', 'proteins').
category_parent('dairy', 'foods').
category_parent('cheeses', 'dairy').
category_parent('grains', 'foods').
category_parent('breads', 'grains').
category_parent('pasta and noodles', 'grains').
category_parent('flours and powders', 'foods').
category_parent('liquids', 'foods').
category_parent('beverages', 'liquids').
category_parent('broths', 'liquids').
category_parent('food mixtures', 'foods').
category_parent('dishes', 'foods').
category_parent('salads', 'dishes').
category_parent('soups and curries', 'dishes').
category_parent('sandwiches', 'dishes').
category_parent('desserts', 'dishes').
category_parent('utensils', 'kitchen objects').
category_parent('cutlery', 'utensils').
category_parent('eating utensils', 'utensils').
category_parent('cooking utensils', 'utensils').
category_parent('food preparation tools', 'utensils').
category_parent('containers', 'kitchen objects').
category_parent('open containers', 'containers').
category_parent('dishware', 'containers').
category_parent('closed containers', 'containers').
category_parent('cookware', 'kitchen objects').
category_parent('bakeware', 'cookware').
category_parent('covers and wraps', 'kitchen objects').
category_parent('appliances', 'kitchen objects').
category_parent('kitchen fixtures', 'kitchen objects').
category_parent('work surfaces', 'kitchen fixtures').
category_parent('waste', 'kitchen objects').
category_parent('unspecified objects', 'kitchen objects').

%   object_category(Label, Category)

% leafy vegetables
object_category('lettuce', 'leafy vegetables').
object_category('kale', 'leafy vegetables').
object_category('escarole', 'leafy vegetables').
object_category('green', 'leafy vegetables').
object_category('basil leaf', 'leafy vegetables').
object_category('spinach', 'leafy vegetables').
object_category('cabbage', 'leafy vegetables').

% root vegetables
object_category('carrot', 'root vegetables').
object_category('potato', 'root vegetables').
object_category('radish', 'root vegetables').
object_category('galangal', 'root vegetables').
object_category('turnip', 'root vegetables').
object_category('beet', 'root vegetables').
object_category('ginger', 'root vegetables').

% allium vegetables
object_category('onion', 'allium vegetables').
object_category('garlic', 'allium vegetables').
object_category('scallion', 'allium vegetables').
object_category('leek', 'allium vegetables').
object_category('shallot', 'allium vegetables').

% fruit vegetables
object_category('tomato', 'fruit vegetables').
object_category('cucumber', 'fruit vegetables').
object_category('zucchini', 'fruit vegetables').
object_category('green pepper', 'fruit vegetables').
object_category('sweet pepper', 'fruit vegetables').
object_category('avocado', 'fruit vegetables').
object_category('black olive', 'fruit vegetables').
object_category('eggplant', 'fruit vegetables').

% vegetables
object_category('broccoli', 'vegetables').
object_category('celery', 'vegetables').
object_category('bean sprout', 'vegetables').
object_category('corn', 'vegetables').

% legumes
object_category('kidney bean', 'legumes').
object_category('peanut', 'legumes').
object_category('bean', 'legumes').

% citrus fruits
object_category('orange', 'citrus fruits').
object_category('lemon', 'citrus fruits').
object_category('lime', 'citrus fruits').

% berries
object_category('strawberry', 'berries').
object_category('blueberry', 'berries').

% melons
object_category('watermelon', 'melons').

% fruits
object_category('banana', 'fruits').
object_category('apple', 'fruits').

% spices
object_category('salt', 'spices').
object_category('sea salt', 'spices').
object_category('garlic salt', 'spices').
object_category('black pepper', 'spices').
object_category('pepper', 'spices').
object_category('paprika', 'spices').
object_category('nutmeg', 'spices').
object_category('curry powder', 'spices').
object_category('italian seasoning', 'spices').
object_category('chipotle', 'spices').
object_category('cinnamon', 'spices').

% herbs
object_category('oregano', 'herbs').
object_category('dill', 'herbs').
object_category('parsley', 'herbs').
object_category('basil', 'herbs').
object_category('lemon grass', 'herbs').

% condiments
object_category('mayonnaise', 'condiments').
object_category('mustard', 'condiments').
object_category('relish', 'condiments').
object_category('hot sauce', 'condiments').
object_category('soy sauce', 'condiments').
object_category('worcestershire sauce', 'condiments').
object_category('jelly', 'condiments').
object_category('ketchup', 'condiments').

% sauces
object_category('alfredo sauce', 'sauces').
object_category('chipotle sauce', 'sauces').
object_category('enchilada sauce', 'sauces').
object_category('curry sauce', 'sauces').
object_category('salad dressing', 'sauces').
object_category('greek salad dressing', 'sauces').
object_category('curry paste', 'sauces').
object_category('shrimp paste', 'sauces').
object_category('roux', 'sauces').
object_category('garlic butter', 'sauces').

% sweeteners
object_category('sugar', 'sweeteners').
object_category('refined sugar', 'sweeteners').
object_category('corn syrup', 'sweeteners').
object_category('maple syrup', 'sweeteners').
object_category('sugar syrup', 'sweeteners').
object_category('honey', 'sweeteners').
object_category('chocolate', 'sweeteners').
object_category('choocolate', 'sweeteners').

% oils
object_category('oil', 'oils').
object_category('olive oil', 'oils').
object_category('vegetable oil', 'oils').

% poultry
object_category('chicken', 'poultry').
object_category('turkey', 'poultry').

% pork
object_category('bacon', 'pork').
object_category('ham', 'pork').
object_category('porkchop', 'pork').
object_category('sausage', 'pork').
object_category('italian sausage', 'pork').

% beef
object_category('beef patty', 'beef').
object_category('beefsteak', 'beef').
object_category('ground beef', 'beef').
object_category('steak', 'beef').

% seafood
object_category('shrimp', 'seafood').

% eggs
object_category('egg', 'eggs').
object_category('egg yolk', 'eggs').
object_category('egg white and yolk', 'eggs').

% soy foods
object_category('tofu', 'soy foods').
object_category('miso', 'soy foods').

% dairy
object_category('milk', 'dairy').
object_category('cream', 'dairy').
object_category('heavy cream', 'dairy').
object_category('butter', 'dairy').
object_category('sour cream', 'dairy').
object_category('coconut milk', 'dairy').

% cheeses
object_category('cheese', 'cheeses').
object_category('feta cheese', 'cheeses').
object_category('parmesan', 'cheeses').

% grains
object_category('rice', 'grains').
object_category('white rice', 'grains').

% breads
object_category('bread', 'breads').
object_category('bread toast', 'breads').
object_category('tortilla', 'breads').
object_category('matzo', 'breads').
object_category('breadcrumb', 'breads').
object_category('pizza dough', 'breads').

% pasta and noodles
object_category('noodle', 'pasta and noodles').
object_category('penne', 'pasta and noodles').

% flours and powders
object_category('flour', 'flours and powders').
object_category('cocoa powder', 'flours and powders').
object_category('baking soda', 'flours and powders').
object_category('coconut milk powder', 'flours and powders').
object_category('instant coffee', 'flours and powders').
object_category('vanilla extract', 'flours and powders').
object_category('corn starch', 'flours and powders').

% beverages
object_category('coffee', 'beverages').
object_category('tea', 'beverages').
object_category('orange juice', 'beverages').
object_category('lemon juice', 'beverages').
object_category('smoothie', 'beverages').
object_category('white wine', 'beverages').
object_category('rice beer', 'beverages').

% liquids
object_category('water', 'liquids').
object_category('boiling water', 'liquids').
object_category('hot water', 'liquids').

% broths
object_category('chicken broth', 'broths').
object_category('soup stock', 'broths').
object_category('dashi', 'broths').

% food mixtures
object_category('batter', 'food mixtures').
object_category('brownie batter', 'food mixtures').
object_category('bean mix', 'food mixtures').
object_category('chipotle mix', 'food mixtures').
object_category('croquette mixture', 'food mixtures').
object_category('dough mixture', 'food mixtures').
object_category('egg mixture', 'food mixtures').
object_category('flour mixture', 'food mixtures').
object_category('matzo mixture', 'food mixtures').
object_category('meat mix', 'food mixtures').
object_category('peanut mixture', 'food mixtures').
object_category('spice mixture', 'food mixtures').
object_category('sugar mixture', 'food mixtures').
object_category('vegetable mix', 'food mixtures').

% salads
object_category('salad', 'salads').
object_category('greek salad', 'salads').
object_category('potato salad', 'salads').

% soups and curries
object_category('soup', 'soups and curries').
object_category('miso soup', 'soups and curries').
object_category('potato soup', 'soups and curries').
object_category('massaman curry', 'soups and curries').

% sandwiches
object_category('sandwich', 'sandwiches').
object_category('club sandwich', 'sandwiches').
object_category('chipotle-avocado sandwich', 'sandwiches').
object_category('hamburger', 'sandwiches').

% desserts
object_category('brownie', 'desserts').
object_category('peanut brittle', 'desserts').
object_category('whipped cream', 'desserts').

% dishes
object_category('enchilada', 'dishes').
object_category('french toast', 'dishes').
object_category('french fries', 'dishes').
object_category('croquette', 'dishes').
object_category('eggs and bacon pizza', 'dishes').
object_category('garlic bread', 'dishes').
object_category('matzo brei', 'dishes').
object_category('pasta alfredo', 'dishes').
object_category('stir-fried rice', 'dishes').

% cutlery
object_category('knife', 'cutlery').
object_category('scissors', 'cutlery').

% eating utensils
object_category('fork', 'eating utensils').
object_category('spoon', 'eating utensils').
object_category('chopstick', 'eating utensils').
object_category('table spoon', 'eating utensils').
object_category('teaspoon', 'eating utensils').

% cooking utensils
object_category('spatula', 'cooking utensils').
object_category('turner', 'cooking utensils').
object_category('ladle', 'cooking utensils').
object_category('whisk', 'cooking utensils').
object_category('tongs', 'cooking utensils').
object_category('brush', 'cooking utensils').
object_category('scraper', 'cooking utensils').
object_category('masher', 'cooking utensils').
object_category('rolling pin', 'cooking utensils').
object_category('pestle', 'cooking utensils').
object_category('toothpick', 'cooking utensils').

% food preparation tools
object_category('grater', 'food preparation tools').
object_category('peeler', 'food preparation tools').
object_category('squeezer', 'food preparation tools').
object_category('can opener', 'food preparation tools').
object_category('pepper mill', 'food preparation tools').
object_category('mortar', 'food preparation tools').
object_category('strainer', 'food preparation tools').
object_category('colander', 'food preparation tools').
object_category('measuring cup', 'food preparation tools').

% open containers
object_category('bowl', 'open containers').
object_category('bow', 'open containers').
object_category('mixing bowl', 'open containers').
object_category('cup', 'open containers').
object_category('drinking glass', 'open containers').
object_category('tea cup', 'open containers').
object_category('blender cup', 'open containers').

% dishware
object_category('plate', 'dishware').
object_category('tray', 'dishware').
object_category('glass tray', 'dishware').

% closed containers
object_category('bag', 'closed containers').
object_category('plastic bag', 'closed containers').
object_category('box', 'closed containers').
object_category('bottle', 'closed containers').
object_category('carton', 'closed containers').
object_category('container', 'closed containers').
object_category('jar', 'closed containers').
object_category('packet', 'closed containers').
object_category('tin can', 'closed containers').
object_category('shaker', 'closed containers').
object_category('tea bag', 'closed containers').

% cookware
object_category('pan', 'cookware').
object_category('pot', 'cookware').
object_category('cooking pan', 'cookware').
object_category('skillet', 'cookware').
object_category('kettle', 'cookware').

% bakeware
object_category('baking tray', 'bakeware').
object_category('sheet', 'bakeware').
object_category('muffin pan', 'bakeware').

% covers and wraps
object_category('pan lid', 'covers and wraps').
object_category('blender lid', 'covers and wraps').
object_category('parchment paper', 'covers and wraps').

% appliances
object_category('blender', 'appliances').
object_category('microwave', 'appliances').
object_category('oven', 'appliances').
object_category('stove', 'appliances').
object_category('toaster', 'appliances').
object_category('fridge', 'appliances').
object_category('refrigerator', 'appliances').
object_category('mixer', 'appliances').
object_category('grill', 'appliances').
object_category('scale', 'appliances').
object_category('grinder', 'appliances').
object_category('electric kettle', 'appliances').

% work surfaces
object_category('cutting board', 'work surfaces').
object_category('surface', 'work surfaces').
object_category('table', 'work surfaces').

% kitchen fixtures
object_category('faucet', 'kitchen fixtures').
object_category('sink', 'kitchen fixtures').
object_category('trash bin', 'kitchen fixtures').

% waste
object_category('garbage', 'waste').
object_category('eggshell', 'waste').

% unspecified objects
object_category('item', 'unspecified objects').
